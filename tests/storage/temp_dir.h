// The storage tests' temp folders: the shared helper with their own prefix.
#pragma once

#include "tests/common/temp_dir.h"

namespace sorter::storage::test_util {

class TempDir : public sorter::test_util::TempDir {
 public:
  TempDir() : sorter::test_util::TempDir("sorter_storage_") {}
};

}  // namespace sorter::storage::test_util
