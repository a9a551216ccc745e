// A preloaded library (LD_PRELOAD) that makes the disk and the process fail where a test says,
// deterministically, for tests/test_faults.cpp. drumdem itself knows nothing of it. Environment:
//   DRUMDEM_FAULT_DISK_BYTES=C         a disk of C bytes for the files the process writes: a write
//                                      that would take more fails with ENOSPC (after writing what
//                                      fits); unlinking, truncating or renaming over a file gives
//                                      its bytes back, as a real file system does.
//   DRUMDEM_FAULT_KILL_AT_RENAME=N     SIGKILL at the N-th rename (1-based), before it happens;
//   DRUMDEM_FAULT_RENAME_MATCH=TEXT    counting only renames whose target contains TEXT.
//   DRUMDEM_FAULT_READONLY_AFTER_RENAME=N  after N renames, the directory takes no new file
//                                      (open with O_CREAT and rename fail with EACCES), as
//                                      `chmod a-w` does for a user other than root.
//   DRUMDEM_FAULT_REPORT=FILE          at exit, writes "bytes B renames R" (all renames) to FILE.
#undef _FORTIFY_SOURCE  // its inline open() wrappers would hide the ones below
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>

namespace {

long long env_number(const char* name) {
  const char* text = getenv(name);
  return text ? atoll(text) : -1;
}

std::atomic<long long> used_bytes;     // on the simulated disk
std::atomic<long long> written_bytes;  // in all, for the report
std::atomic<long long> renames, matching_renames;

long long file_size(const char* path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode) ? static_cast<long long>(st.st_size) : 0;
}
void give_back(long long bytes) {
  long long now = used_bytes.fetch_sub(bytes) - bytes;
  if (now < 0) used_bytes.fetch_add(-now);  // a file that existed before the process
}
bool read_only_now() {
  const long long after = env_number("DRUMDEM_FAULT_READONLY_AFTER_RENAME");
  return after >= 0 && renames.load() >= after;
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* data, size_t size) {
  static ssize_t (*real)(int, const void*, size_t);
  if (!real) real = reinterpret_cast<ssize_t (*)(int, const void*, size_t)>(dlsym(RTLD_NEXT, "write"));
  struct stat st;
  const long long capacity = env_number("DRUMDEM_FAULT_DISK_BYTES");
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return real(fd, data, size);
  if (capacity >= 0) {
    const long long room = capacity - used_bytes.load();
    if (room <= 0) {
      errno = ENOSPC;
      return -1;
    }
    if (static_cast<long long>(size) > room) size = static_cast<size_t>(room);
  }
  const ssize_t done = real(fd, data, size);
  if (done > 0) {
    used_bytes.fetch_add(done);
    written_bytes.fetch_add(done);
  }
  return done;
}

int open_with(const char* symbol, const char* path, int flags, mode_t mode) {
  auto real = reinterpret_cast<int (*)(const char*, int, ...)>(dlsym(RTLD_NEXT, symbol));
  if ((flags & O_CREAT) && read_only_now() && access(path, F_OK) != 0) {
    errno = EACCES;
    return -1;
  }
  if ((flags & O_TRUNC) && (flags & (O_WRONLY | O_RDWR))) give_back(file_size(path));
  return real(path, flags, mode);
}
int open(const char* path, int flags, ...) {
  mode_t mode = 0;
  if (flags & O_CREAT) {
    va_list ap;
    va_start(ap, flags);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  return open_with("open", path, flags, mode);
}
int open64(const char* path, int flags, ...) {
  mode_t mode = 0;
  if (flags & O_CREAT) {
    va_list ap;
    va_start(ap, flags);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  return open_with("open64", path, flags, mode);
}

int rename(const char* from, const char* to) noexcept {
  static int (*real)(const char*, const char*);
  if (!real) real = reinterpret_cast<int (*)(const char*, const char*)>(dlsym(RTLD_NEXT, "rename"));
  const char* match = getenv("DRUMDEM_FAULT_RENAME_MATCH");
  const long long kill_at = env_number("DRUMDEM_FAULT_KILL_AT_RENAME");
  if (!match || strstr(to, match)) {
    if (matching_renames.fetch_add(1) + 1 == kill_at) kill(getpid(), SIGKILL);
  }
  if (read_only_now()) {
    errno = EACCES;
    return -1;
  }
  const long long replaced = file_size(to);
  const int result = real(from, to);
  if (result == 0) {
    give_back(replaced);
    renames.fetch_add(1);
  }
  return result;
}

int unlink(const char* path) noexcept {
  static int (*real)(const char*);
  if (!real) real = reinterpret_cast<int (*)(const char*)>(dlsym(RTLD_NEXT, "unlink"));
  const long long size = file_size(path);
  const int result = real(path);
  if (result == 0) give_back(size);
  return result;
}

__attribute__((destructor)) void report_at_exit() {
  const char* file = getenv("DRUMDEM_FAULT_REPORT");
  if (!file) return;
  FILE* out = fopen(file, "w");
  if (!out) return;
  fprintf(out, "bytes %lld renames %lld\n", written_bytes.load(), renames.load());
  fclose(out);
}

}  // extern "C"
