// PowerCutVfs: what it models and why is in power_cut_vfs.h. In short: the real file is the
// disk and holds only synced data; what SQLite wrote since a file's last xSync lives in
// memory as dirty blocks until that xSync, and a power cut throws it away.
#include "tests/storage/power_cut_vfs.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <random>
#include <type_traits>
#include <vector>

namespace sorter::storage::test_util {

namespace {

// The unit of pending data: SQLite's page and sector size here, and the granularity at
// which a power cut may keep some unsynced writes.
constexpr int64_t kBlock = 4096;

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "PowerCutVfs: %s\n", what.c_str());
  std::abort();
}

// Reads the real file, zeros past its end. False on an I/O error.
bool PreadFully(int fd, int64_t offset, unsigned char* buf, int64_t n) {
  while (n > 0) {
    const ssize_t got = ::pread(fd, buf, static_cast<size_t>(n), offset);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return false;
    if (got == 0) {
      std::memset(buf, 0, static_cast<size_t>(n));
      return true;
    }
    buf += got;
    offset += got;
    n -= got;
  }
  return true;
}

bool PwriteFully(int fd, int64_t offset, const unsigned char* buf, int64_t n) {
  while (n > 0) {
    const ssize_t put = ::pwrite(fd, buf, static_cast<size_t>(n), offset);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) return false;
    buf += put;
    offset += put;
    n -= put;
  }
  return true;
}

int64_t RealSize(int fd) {
  struct stat st {};
  return ::fstat(fd, &st) == 0 ? static_cast<int64_t>(st.st_size) : 0;
}

}  // namespace

// One named file: its durable contents are the real file (read and written with `fd`, not
// through SQLite's unix file, so that a cut can write kept blocks even when no handle is
// open); its current contents are those plus `dirty` and `size`. Guarded by the VFS's mu_.
struct PowerCutVfs::FileState {
  std::string path;
  int fd = -1;
  ino_t inode = 0;
  int64_t durable_size = 0;  // the real file's size
  int64_t size = 0;          // the current size
  // Bytes at or past this offset that are not in a dirty block read as zeros: a truncation
  // since the last sync cut them off, though the real file still has them. <= size.
  int64_t clean_limit = 0;
  // Block index -> the block's current contents (kBlock bytes, zeros past `size`).
  std::map<int64_t, std::vector<unsigned char>> dirty;

  ~FileState() {
    if (fd >= 0) ::close(fd);
  }

  bool Read(int64_t offset, unsigned char* buf, int64_t n) const {
    while (n > 0) {
      const int64_t block = offset / kBlock;
      const int64_t in_block = offset % kBlock;
      const int64_t len = std::min(n, kBlock - in_block);
      if (auto it = dirty.find(block); it != dirty.end()) {
        std::memcpy(buf, it->second.data() + in_block, static_cast<size_t>(len));
      } else {
        const int64_t from_real = std::clamp<int64_t>(clean_limit - offset, 0, len);
        if (!PreadFully(fd, offset, buf, from_real)) return false;
        std::memset(buf + from_real, 0, static_cast<size_t>(len - from_real));
      }
      buf += len;
      offset += len;
      n -= len;
    }
    return true;
  }

  std::vector<unsigned char>* Dirty(int64_t block) {
    auto it = dirty.find(block);
    if (it != dirty.end()) return &it->second;
    std::vector<unsigned char> contents(kBlock);
    if (!Read(block * kBlock, contents.data(), kBlock)) return nullptr;
    return &dirty.emplace(block, std::move(contents)).first->second;
  }

  bool Write(int64_t offset, const unsigned char* buf, int64_t n) {
    const int64_t end = offset + n;
    while (n > 0) {
      const int64_t in_block = offset % kBlock;
      const int64_t len = std::min(n, kBlock - in_block);
      std::vector<unsigned char>* block = Dirty(offset / kBlock);
      if (block == nullptr) return false;
      std::memcpy(block->data() + in_block, buf, static_cast<size_t>(len));
      buf += len;
      offset += len;
      n -= len;
    }
    size = std::max(size, end);
    return true;
  }

  bool Truncate(int64_t new_size) {
    if (new_size >= size) {
      size = new_size;  // the gap reads as zeros: dirty blocks are zero past `size`, the rest past clean_limit
      return true;
    }
    if (new_size % kBlock != 0) {
      std::vector<unsigned char>* block = Dirty(new_size / kBlock);
      if (block == nullptr) return false;
      std::fill(block->begin() + new_size % kBlock, block->end(), 0);
    }
    dirty.erase(dirty.lower_bound((new_size + kBlock - 1) / kBlock), dirty.end());
    size = new_size;
    clean_limit = std::min(clean_limit, new_size);
    return true;
  }

  // Writes one dirty block to the real file, clipped to the current size.
  bool WriteBack(int64_t block, const std::vector<unsigned char>& contents) {
    const int64_t offset = block * kBlock;
    const int64_t len = std::min(kBlock, size - offset);
    if (len <= 0) return true;
    if (!PwriteFully(fd, offset, contents.data(), len)) return false;
    durable_size = std::max(durable_size, offset + len);
    return true;
  }

  bool Sync() {
    if (durable_size > clean_limit) {
      if (::ftruncate(fd, clean_limit) != 0) return false;
    }
    durable_size = std::min(durable_size, clean_limit);
    for (const auto& [block, contents] : dirty) {
      if (!WriteBack(block, contents)) return false;
    }
    if (::ftruncate(fd, size) != 0) return false;
    durable_size = clean_limit = size;
    dirty.clear();
    return true;
  }

  // A power cut: each pending block and a pending truncation survive with
  // `keep_probability`; everything else reverts to the last synced contents.
  void Cut(double keep_probability, std::mt19937_64* rng, int64_t* dropped, int64_t* kept) {
    std::bernoulli_distribution keep(keep_probability);
    if (keep_probability > 0 && durable_size > clean_limit && keep(*rng)) {
      if (::ftruncate(fd, clean_limit) == 0) durable_size = clean_limit;
    }
    for (const auto& [block, contents] : dirty) {
      if (keep_probability > 0 && keep(*rng) && WriteBack(block, contents)) {
        ++*kept;
      } else {
        ++*dropped;
      }
    }
    dirty.clear();
    durable_size = size = clean_limit = RealSize(fd);
  }
};

// The sqlite3_file SQLite allocates (szOsFile bytes) for a modelled file: this header,
// then the unix VFS's own file, which keeps the locks and the WAL index.
struct PowerCutVfs::File {
  sqlite3_file base;  // first: SQLite only sees this
  PowerCutVfs* vfs;
  std::shared_ptr<FileState> state;
  sqlite3_file* real;
};

struct PowerCutVfsMethods {
  using File = PowerCutVfs::File;
  using FileState = PowerCutVfs::FileState;
  static_assert(std::is_standard_layout_v<File>, "SQLite's sqlite3_file* must point at File");
  // Where the unix file starts, aligned for it.
  static constexpr int kFileHeaderSize = static_cast<int>(
      (sizeof(File) + alignof(std::max_align_t) - 1) / alignof(std::max_align_t) * alignof(std::max_align_t));

  static File* Of(sqlite3_file* f) { return reinterpret_cast<File*>(f); }
  static PowerCutVfs* Of(sqlite3_vfs* v) { return static_cast<PowerCutVfs*>(v->pAppData); }

  // --- the file ---------------------------------------------------------------------------
  static int Close(sqlite3_file* f) {
    File* file = Of(f);
    int rc = SQLITE_OK;
    if (file->real->pMethods != nullptr) rc = file->real->pMethods->xClose(file->real);
    {
      std::lock_guard lock(file->vfs->mu_);
      file->state.reset();  // the pending writes stay: closing a file does not sync it
    }
    file->~File();
    return rc;
  }

  static int Read(sqlite3_file* f, void* buf, int amount, sqlite3_int64 offset) {
    File* file = Of(f);
    std::lock_guard lock(file->vfs->mu_);
    FileState& st = *file->state;
    auto* out = static_cast<unsigned char*>(buf);
    const int64_t available = std::clamp<int64_t>(st.size - offset, 0, amount);
    if (!st.Read(offset, out, available)) return SQLITE_IOERR_READ;
    if (available < amount) {
      // SQLite requires the rest zeroed on a short read.
      std::memset(out + available, 0, static_cast<size_t>(amount - available));
      return SQLITE_IOERR_SHORT_READ;
    }
    return SQLITE_OK;
  }

  static int Write(sqlite3_file* f, const void* buf, int amount, sqlite3_int64 offset) {
    File* file = Of(f);
    std::lock_guard lock(file->vfs->mu_);
    if (!file->vfs->PowerForMutatingCallLocked()) return SQLITE_IOERR_WRITE;
    return file->state->Write(offset, static_cast<const unsigned char*>(buf), amount) ? SQLITE_OK
                                                                                      : SQLITE_IOERR_WRITE;
  }

  static int Truncate(sqlite3_file* f, sqlite3_int64 size) {
    File* file = Of(f);
    std::lock_guard lock(file->vfs->mu_);
    if (!file->vfs->PowerForMutatingCallLocked()) return SQLITE_IOERR_TRUNCATE;
    return file->state->Truncate(size) ? SQLITE_OK : SQLITE_IOERR_TRUNCATE;
  }

  static int Sync(sqlite3_file* f, int /*flags*/) {
    File* file = Of(f);
    std::lock_guard lock(file->vfs->mu_);
    ++file->vfs->sync_count_;
    if (!file->vfs->PowerForMutatingCallLocked()) return SQLITE_IOERR_FSYNC;
    return file->state->Sync() ? SQLITE_OK : SQLITE_IOERR_FSYNC;
  }

  static int FileSize(sqlite3_file* f, sqlite3_int64* size) {
    File* file = Of(f);
    std::lock_guard lock(file->vfs->mu_);
    *size = file->state->size;
    return SQLITE_OK;
  }

  // Locks are the process's, not the disk's: the unix file keeps them.
  static int Lock(sqlite3_file* f, int level) { return Of(f)->real->pMethods->xLock(Of(f)->real, level); }
  static int Unlock(sqlite3_file* f, int level) { return Of(f)->real->pMethods->xUnlock(Of(f)->real, level); }
  static int CheckReservedLock(sqlite3_file* f, int* out) {
    return Of(f)->real->pMethods->xCheckReservedLock(Of(f)->real, out);
  }

  // Only the controls that are about locks or the file's identity go to the unix file;
  // the others (size hints, chunk size, mmap size) would change the real file behind the
  // model's back, and SQLite does without them (SQLITE_NOTFOUND).
  static int FileControl(sqlite3_file* f, int op, void* arg) {
    switch (op) {
      case SQLITE_FCNTL_LOCKSTATE:
      case SQLITE_FCNTL_LAST_ERRNO:
      case SQLITE_FCNTL_HAS_MOVED:
        return Of(f)->real->pMethods->xFileControl(Of(f)->real, op, arg);
      default:
        return SQLITE_NOTFOUND;
    }
  }

  static int SectorSize(sqlite3_file*) { return static_cast<int>(kBlock); }
  // A write changes only the bytes written, also across a cut (see the header).
  static int DeviceCharacteristics(sqlite3_file*) { return SQLITE_IOCAP_POWERSAFE_OVERWRITE; }

  // The WAL index goes straight to the unix file's shared memory.
  static int ShmMap(sqlite3_file* f, int page, int page_size, int extend, void volatile** out) {
    return Of(f)->real->pMethods->xShmMap(Of(f)->real, page, page_size, extend, out);
  }
  static int ShmLock(sqlite3_file* f, int offset, int n, int flags) {
    return Of(f)->real->pMethods->xShmLock(Of(f)->real, offset, n, flags);
  }
  static void ShmBarrier(sqlite3_file* f) { Of(f)->real->pMethods->xShmBarrier(Of(f)->real); }
  static int ShmUnmap(sqlite3_file* f, int delete_flag) {
    return Of(f)->real->pMethods->xShmUnmap(Of(f)->real, delete_flag);
  }

  // Version 2: the xShm methods, but no xFetch, so SQLite never maps the real file into
  // memory and every read comes through Read above.
  static constexpr sqlite3_io_methods kIoMethods = {
      2,        Close,      Read,     Write,         Truncate,       Sync,   FileSize, Lock, Unlock,
      CheckReservedLock,    FileControl, SectorSize, DeviceCharacteristics, ShmMap, ShmLock,
      ShmBarrier, ShmUnmap, nullptr,  nullptr};

  // --- the VFS ----------------------------------------------------------------------------
  static int Open(sqlite3_vfs* v, const char* name, sqlite3_file* f, int flags, int* out_flags) {
    PowerCutVfs* vfs = Of(v);
    sqlite3_vfs* unix_vfs = vfs->unix_;
    // Temporary files never outlive a cut: the unix VFS's file in our place, unmodelled
    // (szOsFile is larger than its own).
    if (name == nullptr || (flags & SQLITE_OPEN_DELETEONCLOSE) != 0) {
      return unix_vfs->xOpen(unix_vfs, name, f, flags, out_flags);
    }
    if (vfs->power_is_off()) {
      f->pMethods = nullptr;
      return SQLITE_CANTOPEN;
    }
    File* file = new (f) File{};
    file->base.pMethods = nullptr;  // until the open succeeded: SQLite calls no xClose then
    file->vfs = vfs;
    file->real = reinterpret_cast<sqlite3_file*>(reinterpret_cast<char*>(f) + kFileHeaderSize);
    int rc = unix_vfs->xOpen(unix_vfs, name, file->real, flags, out_flags);
    if (rc != SQLITE_OK) {
      file->~File();
      return rc;
    }
    std::lock_guard lock(vfs->mu_);
    std::shared_ptr<FileState>& state = vfs->files_[name];
    struct stat on_disk {};
    const bool exists = ::stat(name, &on_disk) == 0;
    if (state == nullptr || !exists || state->inode != on_disk.st_ino) {
      // New, or replaced behind the VFS's back: start from what is on the disk.
      state = std::make_shared<FileState>();
      state->path = name;
      state->fd = ::open(name, ((flags & SQLITE_OPEN_READONLY) != 0 ? O_RDONLY : O_RDWR) | O_CLOEXEC);
      if (state->fd < 0) {
        vfs->files_.erase(name);
        file->real->pMethods->xClose(file->real);
        file->~File();
        return SQLITE_CANTOPEN;
      }
      state->inode = on_disk.st_ino;
      state->durable_size = state->size = state->clean_limit = RealSize(state->fd);
    }
    file->state = state;
    if ((flags & SQLITE_OPEN_MAIN_DB) != 0) vfs->databases_.insert(name);
    file->base.pMethods = &kIoMethods;
    return SQLITE_OK;
  }

  static int Delete(sqlite3_vfs* v, const char* name, int sync_dir) {
    PowerCutVfs* vfs = Of(v);
    {
      std::lock_guard lock(vfs->mu_);
      if (vfs->power_off_) return SQLITE_IOERR_DELETE;
      vfs->files_.erase(name);  // a deleted file's pending writes go with it
    }
    return vfs->unix_->xDelete(vfs->unix_, name, sync_dir);
  }

  // Everything else is the unix VFS's.
  static sqlite3_vfs* Unix(sqlite3_vfs* v) { return Of(v)->unix_; }
  static int Access(sqlite3_vfs* v, const char* name, int flags, int* out) {
    return Unix(v)->xAccess(Unix(v), name, flags, out);
  }
  static int FullPathname(sqlite3_vfs* v, const char* name, int n, char* out) {
    return Unix(v)->xFullPathname(Unix(v), name, n, out);
  }
  static void* DlOpen(sqlite3_vfs* v, const char* name) { return Unix(v)->xDlOpen(Unix(v), name); }
  static void DlError(sqlite3_vfs* v, int n, char* out) { Unix(v)->xDlError(Unix(v), n, out); }
  static void (*DlSym(sqlite3_vfs* v, void* handle, const char* symbol))(void) {
    return Unix(v)->xDlSym(Unix(v), handle, symbol);
  }
  static void DlClose(sqlite3_vfs* v, void* handle) { Unix(v)->xDlClose(Unix(v), handle); }
  static int Randomness(sqlite3_vfs* v, int n, char* out) { return Unix(v)->xRandomness(Unix(v), n, out); }
  static int Sleep(sqlite3_vfs* v, int us) { return Unix(v)->xSleep(Unix(v), us); }
  static int CurrentTime(sqlite3_vfs* v, double* out) { return Unix(v)->xCurrentTime(Unix(v), out); }
  static int GetLastError(sqlite3_vfs* v, int n, char* out) { return Unix(v)->xGetLastError(Unix(v), n, out); }
  static int CurrentTimeInt64(sqlite3_vfs* v, sqlite3_int64* out) {
    return Unix(v)->xCurrentTimeInt64(Unix(v), out);
  }
};

PowerCutVfs::PowerCutVfs(std::string name) : name_(std::move(name)) {
  unix_ = sqlite3_vfs_find("unix");
  if (unix_ == nullptr) Die("SQLite has no \"unix\" VFS");
  if (sqlite3_vfs_find(name_.c_str()) != nullptr) Die("a VFS named " + name_ + " is already registered");
  vfs_.iVersion = 2;
  vfs_.szOsFile = PowerCutVfsMethods::kFileHeaderSize + unix_->szOsFile;
  vfs_.mxPathname = unix_->mxPathname;
  vfs_.zName = name_.c_str();
  vfs_.pAppData = this;
  vfs_.xOpen = PowerCutVfsMethods::Open;
  vfs_.xDelete = PowerCutVfsMethods::Delete;
  vfs_.xAccess = PowerCutVfsMethods::Access;
  vfs_.xFullPathname = PowerCutVfsMethods::FullPathname;
  vfs_.xDlOpen = PowerCutVfsMethods::DlOpen;
  vfs_.xDlError = PowerCutVfsMethods::DlError;
  vfs_.xDlSym = PowerCutVfsMethods::DlSym;
  vfs_.xDlClose = PowerCutVfsMethods::DlClose;
  vfs_.xRandomness = PowerCutVfsMethods::Randomness;
  vfs_.xSleep = PowerCutVfsMethods::Sleep;
  vfs_.xCurrentTime = PowerCutVfsMethods::CurrentTime;
  vfs_.xGetLastError = PowerCutVfsMethods::GetLastError;
  vfs_.xCurrentTimeInt64 = PowerCutVfsMethods::CurrentTimeInt64;
  if (const int rc = sqlite3_vfs_register(&vfs_, /*makeDflt=*/0); rc != SQLITE_OK) {
    Die(std::string("sqlite3_vfs_register: ") + sqlite3_errstr(rc));
  }
}

PowerCutVfs::~PowerCutVfs() { sqlite3_vfs_unregister(&vfs_); }

void PowerCutVfs::CutPowerLocked(double keep_probability, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (auto& [path, state] : files_) state->Cut(keep_probability, &rng, &dropped_blocks_, &kept_blocks_);
  power_off_ = true;
  cut_countdown_ = 0;
}

bool PowerCutVfs::PowerForMutatingCallLocked() {
  if (power_off_) return false;
  ++mutating_calls_;
  if (cut_countdown_ > 0 && --cut_countdown_ == 0) {
    CutPowerLocked(armed_keep_probability_, armed_seed_);
    return false;
  }
  return true;
}

void PowerCutVfs::CutPower(double keep_probability, uint64_t seed) {
  std::lock_guard lock(mu_);
  if (!power_off_) CutPowerLocked(keep_probability, seed);
}

void PowerCutVfs::CutPowerAfter(int64_t n, double keep_probability, uint64_t seed) {
  std::lock_guard lock(mu_);
  cut_countdown_ = std::max<int64_t>(n, 1);
  armed_keep_probability_ = keep_probability;
  armed_seed_ = seed;
}

bool PowerCutVfs::power_is_off() const {
  std::lock_guard lock(mu_);
  return power_off_;
}

void PowerCutVfs::RestorePower() {
  std::lock_guard lock(mu_);
  power_off_ = false;
  cut_countdown_ = 0;
  // The WAL index described the WAL as the dead connections saw it; the first connection
  // now rebuilds it from the WAL that survived.
  for (const std::string& db : databases_) ::unlink((db + "-shm").c_str());
}

int64_t PowerCutVfs::sync_count() const {
  std::lock_guard lock(mu_);
  return sync_count_;
}

int64_t PowerCutVfs::mutating_call_count() const {
  std::lock_guard lock(mu_);
  return mutating_calls_;
}

int64_t PowerCutVfs::dropped_block_count() const {
  std::lock_guard lock(mu_);
  return dropped_blocks_;
}

int64_t PowerCutVfs::kept_block_count() const {
  std::lock_guard lock(mu_);
  return kept_blocks_;
}

}  // namespace sorter::storage::test_util
