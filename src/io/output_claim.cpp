#include "io/output_claim.hpp"

#include "io/h5file.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace vs {

namespace fs = std::filesystem;

namespace {

// OUT's partial files and their pids (0 where the name holds no pid).
template <class Each> void for_each_partial(const std::string& out, Each each) {
  std::error_code ec;
  const fs::path p(out);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string stem = p.filename().string() + ".partial-";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(stem)) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + stem.size(), &end, 10);
    each(e.path(), *end == '\0' && pid > 0 ? pid : 0L);
  }
}

// Whether process `pid` exists (EPERM: it exists under another user).
bool alive(long pid) {
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

} // namespace

void remove_stale_partials(const std::string& out) {
  for_each_partial(out, [](const fs::path& path, long pid) {
    std::error_code ec;
    if (pid > 0 && !alive(pid)) fs::remove(path, ec);
  });
}

OutputClaim::OutputClaim(std::string out) : partial_(out + ".partial-" + std::to_string(getpid())) {
  remove_stale_partials(out);
  const int fd = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    partial_.clear();
    throw IoError("cannot write '" + out + "': cannot create its partial file (" + std::strerror(err) + ")");
  }
  ::close(fd);
  // Created first and looked for others after: of two runs starting together, at least one sees the other.
  long other = 0;
  for_each_partial(out, [&](const fs::path&, long pid) {
    if (pid > 0 && pid != getpid() && alive(pid)) other = pid;
  });
  if (other != 0) {
    std::remove(partial_.c_str());
    partial_.clear();
    throw IoError("cannot write '" + out + "': another run (pid " + std::to_string(other) +
                  ") is writing it now; wait for it, or delete " + out + ".partial-" + std::to_string(other) +
                  " if no such run exists");
  }
}

OutputClaim::~OutputClaim() {
  if (!partial_.empty()) std::remove(partial_.c_str());
}

} // namespace vs
