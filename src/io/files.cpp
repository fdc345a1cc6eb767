// SPDX-License-Identifier: MIT
#include "ltsg/io/files.hpp"

#include <sys/stat.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"

namespace ltsg::io {

std::string ProgramIdentityJson() {
  nlohmann::ordered_json j;
  j["program"] = "ltsg";
  j["version"] = kVersion;
  j["git_commit"] = GitCommit();
  j["compiler"] = kCompiler;
  j["build_type"] = kBuildType;
  return j.dump();
}

void CheckRegularFile(const std::string& path, ExitCode code, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;  // the open below reports it
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "",
                     S_ISDIR(st.st_mode) ? "is a directory, expected a file"
                                         : "is not a regular file (a FIFO, socket or device): "
                                           "refused before reading, expected a file",
                     code);
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(path, "",
                     "is " + std::to_string(st.st_size) + " bytes, more than the " +
                         std::to_string(max_bytes) + " such a file may have",
                     code);
}

std::string ReadTextFile(const std::string& path, ExitCode code) {
  CheckRegularFile(path, code);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot be opened for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace ltsg::io
