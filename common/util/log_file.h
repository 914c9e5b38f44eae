// The CSV logs a process writes into its run folder. A process started again
// within one run (a scheduled restart: scripts/experiment passes it
// --append-logs) appends to what its earlier life wrote, so that a restart
// loses no row and the log reads on in time order; otherwise a log starts
// over. Each log's header goes in only where the file has none yet
// (LogHeader).
#pragma once

#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>

namespace drhc {

// Whether this process's logs append: a fact about the process (a later life
// of one the launcher restarted), set once from its command line.
inline bool& AppendLogs() {
  static bool append = false;
  return append;
}

// path opened for writing, at its end when AppendLogs(); throws
// std::runtime_error naming the path when it cannot.
inline std::ofstream OpenLog(const std::string& path) {
  std::ofstream f(path, AppendLogs() ? std::ios::out | std::ios::app | std::ios::ate
                                     : std::ios::out | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write the log " + path);
  return f;
}

// The header line, unless the stream already holds rows (a log reopened to
// append to). A stream that cannot tell its position gets it too.
inline void LogHeader(std::ostream& os, const char* header) {
  if (os.tellp() <= 0) os << header << '\n';
}

}  // namespace drhc
