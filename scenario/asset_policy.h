// Which files a scenario may name (DESIGN.md §6: "no path from the API reaches the
// filesystem outside the results folder ... no error describes a file the tenant did not
// send").
//
// A scenario can name two kinds of file: a scene mesh (SceneMesh.stl_path) and an imported
// air field (JetField.grid_file). Who may name which file depends on where the scenario
// comes from, so the policy is the caller's, not the scenario's:
//  - a tenant's job on sorterd (and the worker that runs it): only paths RELATIVE to the
//    operator's asset folder (sorterd --asset-dir, sorter-worker --asset-dir), resolved with
//    realpath so that neither ".." nor a symbolic link leaves the folder, of a regular file
//    of at most max_bytes. Without an asset folder no path is accepted at all: the tenant
//    sends its mesh as stl_text. (/etc/passwd, /proc/self/environ, /dev/zero, a FIFO or
//    another tenant's result file are then all refused alike, before anything is queued.)
//  - sorter-sim on a user's own machine: any path (LocalFiles()); it is the user's file.
//
// A refusal says what the rule is and never whether the file exists, how large it is or
// what it holds: the same message for every file the policy does not allow.
//
// What a tenant sends instead is content: an asset uploaded once (SorterService.UploadAsset)
// and named by its digest, "sha256:<64 hex>" (SceneMesh.stl_asset, JetField.grid_asset).
// The server checks that the tenant has it; the worker fetches it under the job's lease
// into its scratch folder and lists it in `fetched`, where the compiler finds it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

struct AssetPolicy {
  enum class Mode {
    kNoPaths,      // refuse every path (the default: a tenant without an asset folder)
    kUnderFolder,  // relative paths under `folder`
    kAnyPath,      // the user's own files (sorter-sim)
  };
  Mode mode = Mode::kNoPaths;
  std::string folder;                       // kUnderFolder: absolute, resolved at start-up
  int64_t max_bytes = int64_t{256} << 20;   // a larger file is refused (the STL reader reads it whole)
  // false: check the path but read no file (the server compiles a scenario for its cost
  // without meshes or fields: the worker reads them).
  bool load = true;
  // Assets the worker fetched for this job: digest -> local file.
  std::map<std::string, std::string> fetched;

  static AssetPolicy LocalFiles() {
    AssetPolicy p;
    p.mode = Mode::kAnyPath;
    return p;
  }
};

// An operator's --asset-dir: the resolved folder, or false with *error (it must exist and
// be a directory). `max_bytes` as given (> 0).
bool MakeAssetFolderPolicy(const std::string& folder, int64_t max_bytes, AssetPolicy* out, std::string* error);

// The file to open for the scenario's `given` path, or false with *error = the rule the
// path broke (never a property of the file). `field` is the field path for the message.
bool ResolveAssetPath(const AssetPolicy& policy, const std::string& field, const std::string& given,
                      std::string* resolved, std::string* error);

// "sha256:" and 64 lowercase hex digits.
bool IsAssetDigest(const std::string& s);

// The digest a scenario names `bytes` by: "sha256:" + their SHA-256 in lowercase hex
// (OpenSSL). The server stores uploads under it; the worker checks what it fetched.
std::string AssetDigestOf(const std::string& bytes);

// Every asset the scenario names, as (field path from "spec.scenario", digest), in field
// order: scene meshes' stl_asset and the jet's grid_asset (a sweep's points share it).
std::vector<std::pair<std::string, std::string>> AssetsOf(const v1::Scenario& scenario);

// The local file of asset `digest` (the worker fetched it), or false with *error naming
// the field. With policy.load false (the server's compile) true with *resolved empty.
bool ResolveAssetDigest(const AssetPolicy& policy, const std::string& field, const std::string& digest,
                        std::string* resolved, std::string* error);

}  // namespace sorter::scenario
