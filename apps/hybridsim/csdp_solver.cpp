#include "hybridsim/csdp_solver.hpp"

#include <sys/wait.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "hybrid/errors.hpp"
#include "hybridsim/child_process.hpp"

namespace hybridsim {

namespace {

namespace fs = std::filesystem;
using hybrid::verification::SdpProblem;

// CSDP's parameters, all of them in its order (it reads them positionally):
// its defaults but for the gap and feasibility tolerances (1e-9 instead of
// 1e-8: the proof that follows has a tolerance of its own to meet) and no
// perturbation of the objective (the least certificate is asked for).
constexpr const char* kParameters =
    "axtol=1.0e-9\natytol=1.0e-9\nobjtol=1.0e-9\npinftol=1.0e8\ndinftol=1.0e8\nmaxiter=200\nminstepfrac=0.90\n"
    "maxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\ntweakgap=0\naffine=0\nprintlevel=0\n"
    "perturbobj=0\nfastmode=0\n";

// A temporary folder, removed with its files.
struct TemporaryFolder {
  fs::path path;
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "hybrid-sdp-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw hybrid::InvalidArgument("certify: cannot create a temporary folder");
    path = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// X of the solution file ("2 block row col value" lines), block by block.
std::map<int, Eigen::MatrixXd> primal_blocks(std::istream& in, const SdpProblem& p) {
  std::map<int, Eigen::MatrixXd> X;
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    const int s = std::abs(p.blocks[b]);
    X[static_cast<int>(b) + 1] = Eigen::MatrixXd::Zero(s, s);
  }
  int which = 0, block = 0, r = 0, c = 0;
  double v = 0.0;
  while (in >> which >> block >> r >> c >> v) {
    if (which != 2 || !X.count(block)) continue;
    X[block](r - 1, c - 1) = v;
    X[block](c - 1, r - 1) = v;
  }
  return X;
}

// max_i |tr(F_i X)| / tr(F_0 X) and min eig(X) / max |X|.
void check_farkas(const SdpProblem& p, const std::map<int, Eigen::MatrixXd>& X, SdpSolution& s) {
  std::vector<double> tr(static_cast<std::size_t>(p.variables) + 1, 0.0);
  for (const auto& e : p.entries) {
    const Eigen::MatrixXd& x = X.at(e.block);
    const double w = e.row == e.col ? 1.0 : 2.0;  // F symmetric: both off-diagonal entries
    tr[static_cast<std::size_t>(e.matrix)] += w * e.value * x(e.row - 1, e.col - 1);
  }
  double worst = 0.0, largest = 0.0, least = 0.0;
  for (std::size_t i = 1; i < tr.size(); ++i) worst = std::max(worst, std::abs(tr[i]));
  for (const auto& [b, x] : X) {
    if (x.size() == 0) continue;
    largest = std::max(largest, x.cwiseAbs().maxCoeff());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(x, Eigen::EigenvaluesOnly);
    least = std::min(least, es.eigenvalues().minCoeff());
  }
  s.farkas_residual = tr[0] > 0.0 ? worst / tr[0] : INFINITY;
  s.farkas_least_eigenvalue = largest > 0.0 ? least / largest : -INFINITY;
}

}  // namespace

SdpSolution solve_with_csdp(const SdpProblem& problem) {
  const TemporaryFolder dir;
  const fs::path in = dir.path / "search.dat-s", sol = dir.path / "search.sol";
  {
    std::ofstream f(in);
    write_sdpa(problem, f);
    std::ofstream(dir.path / "param.csdp") << kParameters;
    if (!f) throw hybrid::InvalidArgument("certify: cannot write " + in.string());
  }
  const char* env = std::getenv("HYBRID_CSDP");
  const std::string program = env && *env ? env : "csdp";
  const ChildResult r = run_child({program, in.string(), sol.string()}, "certify", dir.path.string());
  if (WIFEXITED(r.status) && WEXITSTATUS(r.status) == 127 && r.stderr.empty()) {
    throw hybrid::InvalidArgument("certify: cannot run " + program +
                                  " (the SDP solver CSDP: install the Debian package coinor-csdp)");
  }
  SdpSolution s;
  s.code = WIFEXITED(r.status) ? WEXITSTATUS(r.status) : -1;
  s.message = last_line(r.stderr);
  std::ifstream f(sol);
  if (!f) {
    s.status = SdpSolution::Status::failed;
    if (s.message.empty()) s.message = "CSDP exited with status " + std::to_string(s.code) + " and no solution";
    return s;
  }
  std::string first;
  std::getline(f, first);
  std::istringstream ys(first);
  double v = 0.0;
  while (ys >> v) s.y.push_back(v);
  if (s.code == 0 || s.code == 3) {  // 3: partial success, the proof decides
    s.status =
        static_cast<int>(s.y.size()) == problem.variables ? SdpSolution::Status::solved : SdpSolution::Status::failed;
    if (s.status == SdpSolution::Status::failed) s.message = "CSDP's solution has the wrong number of values";
  } else if (s.code == 2) {
    check_farkas(problem, primal_blocks(f, problem), s);
    const bool certified = s.farkas_residual <= 1e-6 && s.farkas_least_eigenvalue >= -1e-8;
    s.status = certified ? SdpSolution::Status::infeasible : SdpSolution::Status::failed;
    if (!certified) s.message = "CSDP says infeasible, but its certificate does not check";
  } else {
    s.status = SdpSolution::Status::failed;
    if (s.message.empty()) s.message = "CSDP exited with status " + std::to_string(s.code);
  }
  return s;
}

}  // namespace hybridsim
