"""check_pair.py CSV JSON: the CSV is complete (a header t,j,..., every row
full of numbers, a final newline) and the summary is valid JSON whose
(t_end, j_end) is the CSV's last row: the two are one run's pair. Exit 0 if
so, else 1 with the reason."""
import json
import sys


def main(csv_path, json_path):
    with open(csv_path, newline="") as f:
        text = f.read()
    if not text.endswith("\n"):
        return "the CSV does not end with a newline (cut short)"
    rows = [r.split(",") for r in text.splitlines()]
    if rows[0][:2] != ["t", "j"]:
        return "the CSV has no header"
    for k, r in enumerate(rows[1:], 2):
        if len(r) != len(rows[0]):
            return f"CSV line {k} has {len(r)} cells"
        [float(v) for v in r]
    with open(json_path) as f:
        summary = json.load(f)
    last = rows[-1]
    if float(last[0]) != summary["t_end"] or int(float(last[1])) != summary["j_end"]:
        return f"the CSV ends at ({last[0]}, {last[1]}), the summary at ({summary['t_end']}, {summary['j_end']})"
    return None


if __name__ == "__main__":
    try:
        problem = main(sys.argv[1], sys.argv[2])
    except Exception as e:  # noqa: BLE001 (any failure to parse is the answer)
        problem = f"{type(e).__name__}: {e}"
    if problem:
        print(problem)
        sys.exit(1)
