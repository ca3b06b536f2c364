#include "granflow/io/atomic_file.hpp"

#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace granflow {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
  return std::filesystem::path(path.string() + ".tmp");
}

void commitTemporaryFile(const std::filesystem::path& temporary,
                         const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + temporary.string() + " to " + path.string() + ": " +
                             ec.message());
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& content) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const auto temporary = temporaryPathFor(path);
  const auto fail = [&](const std::string& what) {
    const std::string cause = describeWriteFailure(temporary, errno);
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             (cause.empty() ? what : cause));
  };
  {
    errno = 0;
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot open " + temporary.string() + " for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) fail("error while writing " + temporary.string());
    out.close();
    if (!out) fail("error while closing " + temporary.string());
  }
  commitTemporaryFile(temporary, path);
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string() + " for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string describeWriteFailure(const std::filesystem::path& path, int error_number) {
  if (error_number == ENOSPC) return "no space left on device";
  if (error_number == EDQUOT) return "disk quota exceeded";
  if (error_number != 0) return std::strerror(error_number);
  // Buffered writers (HDF5) may not leave errno set: look at the device itself.
  struct statvfs device {};
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  if (statvfs(folder.c_str(), &device) == 0 &&
      static_cast<double>(device.f_bavail) * static_cast<double>(device.f_frsize) < 1 << 20)
    return "no space left on device";
  return "";
}

}  // namespace granflow
