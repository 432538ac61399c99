#pragma once
// rename(2) replaces one path atomically, but a set of files (a run's CSV
// and its summary) needs one rename each, and a SIGKILL (or a power cut)
// between two of them would leave a new CSV beside an old summary. A commit
// record makes the set all-or-nothing, as a database's write-ahead log does:
//
//   1. every file is complete under its hidden temporary name (fsync'ed);
//   2. a *prepare* record is written in every other directory of the set,
//      then the *commit* record in the first target's directory (each to a
//      temporary, fsync'ed, renamed, the directory fsync'ed): the commit
//      record existing is the commit point;
//   3. the renames;
//   4. the prepare records, then the commit record, are removed.
//
// A process killed in 2-4 leaves records behind. The next hybridsim that
// publishes into, or reads from, that directory finishes the set (a commit
// record: the renames still due) or discards it (a prepare record whose
// commit record does not exist: its temporaries removed), holding the
// directory's lock, so that the set appears whole or not at all. The
// temporaries of a process killed in step 1 (no record names them) are
// removed too: a live writer holds an flock on each of its temporaries, a
// dead one's lock is gone with it.
//
// Records are JSON naming the commit record, the prepare records and each
// file's temporary and target, all by absolute path (publish_record_text.hpp).
#include <filesystem>
#include <string>
#include <vector>

namespace hybridsim {

struct PublishEntry {
  std::filesystem::path temporary;  // complete, in the target's directory
  std::filesystem::path target;
};

// The records of one publish of two or more files: constructed after every
// file is complete and before the first rename; retire() after the last.
// The caller holds the lock of every directory of the set.
class PublishRecord {
 public:
  // Throws hybrid::InvalidArgument (nothing renamed yet; the records
  // written so far are removed) when a record cannot be made durable.
  explicit PublishRecord(const std::vector<PublishEntry>& entries);
  ~PublishRecord();
  PublishRecord(const PublishRecord&) = delete;
  PublishRecord& operator=(const PublishRecord&) = delete;

  // Every rename done: the records go (prepares first, see above).
  void retire();

 private:
  std::filesystem::path commit_;
  std::vector<std::filesystem::path> prepares_;
  bool committed_ = false;
  bool retired_ = false;
};

// A fresh hidden temporary name next to `target`, keeping its extension
// (matplotlib reads the format from it): DIR/.NAME.hybridsim-<pid>-<n>.tmp<ext>.
std::filesystem::path temporary_for(const std::filesystem::path& target);

// Whether a file name (no directory) is one of those temporaries.
bool is_hybridsim_temporary(const std::string& name);

// Finishes or discards every publish a killed process left in `dir` and
// removes its abandoned temporaries. The caller holds dir's lock.
void recover_interrupted_publishes(const std::filesystem::path& dir);

// The same for a reader of `file`, taking the directory's lock itself;
// best effort (a directory it cannot change is left as it is).
void recover_before_reading(const std::filesystem::path& file);

}  // namespace hybridsim
