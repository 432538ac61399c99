#pragma once
// Every file hybridsim writes goes through here, so that a file is either
// the previous complete one or the new complete one, never half-written:
//
//   1. the data goes to a temporary in the target's own directory (an
//      unnamed O_TMPFILE inode where the file system has them: a kill at any
//      moment leaves nothing behind; else a hidden named temporary, removed
//      on every error path);
//   2. it is flushed, fsync'ed and closed, and every step is checked (a
//      full disk shows up at write, at fsync or at close, depending on the
//      file system);
//   3. only then is it renamed over the target (rename(2) is atomic).
//
// Several files (a run's CSV and summary) are published together: every
// one is written and checked first, then all are renamed while an advisory
// lock (flock) is held on every target's directory, with SIGINT, SIGTERM,
// SIGHUP and SIGQUIT blocked, so that two runs on the same paths end with
// one run's set, never a mix; a commit record (publish_record.hpp) makes
// the set whole even when the process is killed (SIGKILL) between two
// renames: the next hybridsim that publishes into or reads from the
// directory finishes it.
//
// A target that exists and is not a regular file (/dev/null, /dev/full, a
// FIFO) cannot be replaced: it is written in place, still checked.
// Any failure throws hybrid::InvalidArgument naming the target and the
// system's reason (exit status 2, one `hybridsim: error:` line).
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace hybridsim {

class PendingOutput {
 public:
  // Opens the temporary next to `target`. `named` forces a named temporary
  // (for a writer that needs a path, or when many files are pending at once).
  explicit PendingOutput(std::string target, bool named = false);
  ~PendingOutput();  // removes the temporary unless it was published
  PendingOutput(const PendingOutput&) = delete;
  PendingOutput& operator=(const PendingOutput&) = delete;

  const std::string& target() const { return target_; }
  // Where the data goes (write through stream()).
  std::ostream& stream();
  // A named temporary's path, for a writer in another process (the plot
  // script). It keeps the target's extension (matplotlib reads the format
  // from it). Empty for an unnamed temporary.
  const std::string& temporary_path() const { return temp_path_; }
  // Flushes, fsyncs and closes; throws on any failure. Called by publish.
  void finish();

 private:
  friend void publish_together(const std::vector<PendingOutput*>& files);
  void rename_into_place();
  void open_named_temporary();
  void give_name();  // an unnamed temporary gets a hidden name (publish)

  struct Sink;
  std::string target_;     // after resolving a symbolic link to its file
  std::string temp_path_;  // named temporary, or "" (unnamed / in place)
  int fd_ = -1;
  int lock_fd_ = -1;       // holds the temporary's flock until it is published
  bool in_place_ = false;  // not a regular file: written directly
  bool finished_ = false;
  bool published_ = false;
  std::unique_ptr<Sink> sink_;
};

// Finishes every file, then renames them all into place under one lock.
void publish_together(const std::vector<PendingOutput*>& files);

// One file: `write` fills the stream, then it is published.
void write_file_atomically(const std::string& target, const std::function<void(std::ostream&)>& write);

// Standard output at exit: flushes it and returns the error text ("" when
// every byte was written), e.g. "cannot write standard output: No space
// left on device".
std::string standard_output_problem(std::ostream& out);

}  // namespace hybridsim
