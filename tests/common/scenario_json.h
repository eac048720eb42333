// A scenario file (protobuf's JSON mapping of sorter.v1.Scenario) as the tests load it;
// a file that does not parse fails the calling test.
#pragma once

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "sorter/v1/scenario.pb.h"

namespace sorter::test_util {

inline v1::Scenario LoadScenarioJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok()) << path;
  return s;
}

}  // namespace sorter::test_util
