// PowerCutVfs: a test-only SQLite VFS that simulates power cuts, after SQLite's own crash
// tests (src/test6.c, the "crash" VFS).
//
// Why: the job store promises that an acknowledged call is durable (storage/job_store.h:
// synchronous=FULL, group commit answers nobody before its COMMIT). Killing the process
// (tests/integration/e2e_server_crash_test.cc) does not test that: the kernel's page cache
// survives a SIGKILL, so a store that never fsyncs passes it. Only losing what was written
// but not synced does, and that is what this VFS does, in one process and deterministically.
//
// What it models. It wraps SQLite's "unix" VFS. Every named file opened through it (the
// database, its -wal, a rollback journal) has two contents:
//  - durable: what the real file holds. Only xSync writes to it, so the real file is always
//    exactly what would be on the disk after a power cut;
//  - current: durable plus the writes and truncations since the file's last xSync, kept in
//    memory as dirty 4 KiB blocks and a size. Reads and xFileSize see the current contents.
// xSync moves a file's pending writes to the real file. It does not fsync the real file:
// the process outlives the simulated cut, so the OS page cache is the "disk" here.
// CutPower() drops every pending write of every file (the files revert to their last
// synced contents) and turns the power off: from then on every write, sync, truncate,
// delete and open fails with an I/O error, as on a machine that is gone, until
// RestorePower(). A power cut can also let each pending 4 KiB block (and each pending
// truncation) survive on its own with a probability, seeded: the kernel wrote back some
// dirty pages, in no particular order, before the cut. Bytes that were not written since
// the last sync never change (SQLite's powersafe-overwrite assumption, which the unix VFS
// also reports). CutPowerAfter(n) arms the cut inside the n-th following write/sync/
// truncate call, which fails: a deterministic cut in the middle of a transaction.
//
// What it does not model: directory entries. Creating and deleting a file take effect at
// once and survive every cut (a file created but never synced survives empty); SQLite
// fsyncs the directory after creating a WAL or journal, so this is what it relies on
// anyway. Temporary files (no name, or delete-on-close) pass straight to "unix". So does
// the WAL index (-shm, through the xShm methods): it is memory shared by the connections
// and is rebuilt from the WAL when the first connection after a cut opens the database;
// RestorePower() deletes the -shm files to make that explicit (the unix VFS would also
// reset a -shm no connection holds). Torn sector writes (a 4 KiB write half on disk) are
// not modelled: a block survives whole or not at all.
//
// Use: register the VFS, open the store with SqliteStoreOptions::vfs_name = name(), work,
// CutPower(), join every thread using the store, destroy the store (its connection's last
// writes fail: the power is off), RestorePower(), and open the store again. Every
// connection to a file must be closed before RestorePower().
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

namespace sorter::storage::test_util {

class PowerCutVfs {
 public:
  // Registers the VFS `name` (not as the default); dies if "unix" is missing or `name` is
  // taken. One instance per name at a time.
  explicit PowerCutVfs(std::string name);
  // Unregisters it; every file opened through it must be closed by then.
  ~PowerCutVfs();
  PowerCutVfs(const PowerCutVfs&) = delete;
  PowerCutVfs& operator=(const PowerCutVfs&) = delete;

  const std::string& name() const { return name_; }

  // Cuts the power now: every pending write is dropped, except that with
  // keep_probability > 0 each pending block and truncation survives with that probability
  // (drawn from `seed`, in file name and offset order, so a cut is reproducible).
  void CutPower(double keep_probability = 0.0, uint64_t seed = 0);
  // Cuts the power inside the n-th (n >= 1) write, sync or truncate from now on; that call
  // and every later one fail. Replaces an earlier arming.
  void CutPowerAfter(int64_t n, double keep_probability = 0.0, uint64_t seed = 0);
  bool power_is_off() const;
  // Turns the power back on and deletes the -shm of every database this VFS opened.
  void RestorePower();

  // Counters since construction: calls of xSync (each commit of the store is one or two),
  // and write/sync/truncate calls (CutPowerAfter's unit).
  int64_t sync_count() const;
  int64_t mutating_call_count() const;
  // Pending blocks dropped and kept by all power cuts so far.
  int64_t dropped_block_count() const;
  int64_t kept_block_count() const;

 private:
  struct FileState;
  struct File;
  friend struct PowerCutVfsMethods;

  void CutPowerLocked(double keep_probability, uint64_t seed);
  // Counts one write/sync/truncate; false when the power is (or just went) off.
  bool PowerForMutatingCallLocked();

  std::string name_;
  sqlite3_vfs vfs_{};
  sqlite3_vfs* unix_ = nullptr;

  mutable std::mutex mu_;  // guards everything below and every file's state
  std::map<std::string, std::shared_ptr<FileState>> files_;  // full path -> state
  std::set<std::string> databases_;                          // main database paths seen
  bool power_off_ = false;
  int64_t cut_countdown_ = 0;  // > 0: calls until the armed cut
  double armed_keep_probability_ = 0.0;
  uint64_t armed_seed_ = 0;
  int64_t sync_count_ = 0;
  int64_t mutating_calls_ = 0;
  int64_t dropped_blocks_ = 0;
  int64_t kept_blocks_ = 0;
};

}  // namespace sorter::storage::test_util
