// The tenants configuration (server/auth_config.h) and what quotas measure of a job
// (server/job_quotas.h): token hashing, every config error naming its field, token lookup,
// and the sizes of the example scenarios. The calls themselves are covered end to end in
// tests/integration/e2e_auth_test.cc.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "scenario/run_kinds.h"
#include "server/auth_config.h"
#include "scenario/job_cost.h"
#include "tests/scenario/cost_of.h"
#include "server/job_quotas.h"
#include "tests/common/scenario_json.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario LoadScenario(const std::string& name) {
  return test_util::LoadScenarioJson(std::string(SORTER_SOURCE_DIR) + "/scenarios/" + name);
}

Status FromJson(const std::string& json, std::unique_ptr<AuthConfig>* out) {
  v1::AuthConfig config;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &config).ok()) << json;
  return AuthConfig::FromProto(config, out);
}

const std::string kHashA = Sha256Hex("token-a");
const std::string kHashW = Sha256Hex("token-w");

TEST(Sha256Hex, MatchesTheStandardTestVector) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(RandomTokenHex().size(), 64u);
  EXPECT_NE(RandomTokenHex(), RandomTokenHex());
}

TEST(AuthConfig, MapsTokensToTenantsAndKeepsWorkerTokensApart) {
  std::unique_ptr<AuthConfig> auth;
  ASSERT_TRUE(FromJson(R"({"tenants": [{"name": "a", "tokenSha256": [")" + kHashA +
                           R"("], "quotas": {"maxQueuedJobs": 3}}],
                           "workers": [{"name": "w", "tokenSha256": ")" + kHashW + R"("}]})",
                       &auth)
                  .ok());
  const v1::TenantConfig* tenant = auth->TenantForToken("token-a");
  ASSERT_NE(tenant, nullptr);
  EXPECT_EQ(tenant->name(), "a");
  EXPECT_EQ(tenant->quotas().max_queued_jobs(), 3);
  EXPECT_EQ(auth->TenantForToken("token-w"), nullptr);
  EXPECT_EQ(auth->TenantForToken(kHashA), nullptr) << "the hash itself is no token";
  EXPECT_TRUE(auth->IsWorkerToken("token-w"));
  EXPECT_FALSE(auth->IsWorkerToken("token-a"));
  auth->AddWorkerTokenHash("local", Sha256Hex("local-token"));
  EXPECT_TRUE(auth->IsWorkerToken("local-token"));
}

TEST(AuthConfig, ErrorsNameTheField) {
  const std::string ok_tenant = R"({"name": "a", "tokenSha256": [")" + kHashA + R"("]})";
  const struct {
    std::string json;
    std::string error;
  } cases[] = {
      {R"({})", "tenants: at least one tenant"},
      {R"({"tenants": [{"name": "", "tokenSha256": [")" + kHashA + R"("]}]})", "tenants[0].name: must match"},
      {R"({"tenants": [{"name": "a/b", "tokenSha256": [")" + kHashA + R"("]}]})", "tenants[0].name: must match"},
      {R"({"tenants": [{"name": "a"}]})", "tenants[0].token_sha256: at least one"},
      {R"({"tenants": [{"name": "a", "tokenSha256": ["token-a"]}]})", "tenants[0].token_sha256[0]: must be 64"},
      {R"({"tenants": [{"name": "a", "tokenSha256": [")" + Sha256Hex("x").substr(0, 63) + R"(A"]}]})",
       "tenants[0].token_sha256[0]: must be 64 lowercase hex"},
      {R"({"tenants": [)" + ok_tenant + "," + ok_tenant + "]}", "tenants[1].name: \"a\" appears twice"},
      {R"({"tenants": [{"name": "a", "tokenSha256": [")" + kHashA + R"("], "quotas": {"maxParticles": -1}}]})",
       "tenants[0].quotas.max_particles: must be >= 0"},
      {R"({"tenants": [)" + ok_tenant + R"(], "workers": [{"name": "w", "tokenSha256": ")" + kHashA + R"("}]})",
       "workers[0].token_sha256: is also a tenant's token"},
      {R"({"tenants": [)" + ok_tenant + R"(], "workers": [{"name": "w"}]})", "workers[0].token_sha256: must be 64"},
  };
  for (const auto& c : cases) {
    std::unique_ptr<AuthConfig> auth;
    const Status s = FromJson(c.json, &auth);
    EXPECT_FALSE(s.ok()) << c.json;
    EXPECT_NE(s.message().find(c.error), std::string::npos) << s.message() << "\nwanted: " << c.error;
  }
}

TEST(AuthConfig, LoadNamesTheFileOnBadJson) {
  const std::string path = ::testing::TempDir() + "/auth_bad.json";
  std::ofstream(path) << "{\"tenants\": [{\"nme\": \"a\"}]}";
  std::unique_ptr<AuthConfig> auth;
  const Status s = AuthConfig::Load(path, &auth);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  EXPECT_FALSE(AuthConfig::Load(path + ".missing", &auth).ok());
  std::remove(path.c_str());
}

// The placeholder tokens of docker/k8s/secret.yaml are public: a config holding one of
// their hashes does not load.
TEST(AuthConfigLoad, ThePublicPlaceholderTokensAreRefused) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/placeholder_auth.json";
  std::ofstream(path) << R"({"tenants": [{"name": "nightly", "tokenSha256": [")" +
                             Sha256Hex("placeholder-nightly-token-replace-me") + R"("]}]})";
  std::unique_ptr<AuthConfig> config;
  const Status s = AuthConfig::Load(path, &config);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("tenants[0].token_sha256[0]: is the hash of the public placeholder token"),
            std::string::npos)
      << s.message();
}

TEST(JobQuotas, NoQuotasNeedNoStore) {
  Tenant tenant;
  tenant.name = "local";
  const v1::Scenario sweep = LoadScenario("small_sweep.json");
  EXPECT_TRUE(CheckQuotas(tenant, JobCeilings{}, CostOf(sweep), sweep).ok());
  tenant.quotas.set_max_sweep_points(1);
  const grpc::Status s = CheckQuotas(tenant, JobCeilings{}, CostOf(sweep), sweep);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(s.error_message().find("quota max_sweep_points of tenant local: limit 1, this sweep has"),
            std::string::npos)
      << s.error_message();
}

// The old quota names are aliases: the smaller non-zero limit holds and is named.
TEST(JobQuotas, OldNamesAreAliasesOfTheCostUnits) {
  Tenant tenant;
  tenant.name = "t";
  const v1::Scenario sorting = LoadScenario("small_sorting.json");  // 1.2 s
  const JobCost cost = CostOf(sorting);
  tenant.quotas.set_max_simulated_time(1.0);
  tenant.quotas.set_max_job_simulated_seconds(100.0);
  grpc::Status s = CheckQuotas(tenant, JobCeilings{}, cost, sorting);
  EXPECT_NE(s.error_message().find("quota max_simulated_time of tenant t: limit 1 s simulated"), std::string::npos)
      << s.error_message();
  tenant.quotas.set_max_simulated_time(0);
  tenant.quotas.set_max_job_simulated_seconds(1.1);
  s = CheckQuotas(tenant, JobCeilings{}, cost, sorting);
  EXPECT_NE(s.error_message().find("quota max_job_simulated_seconds of tenant t: limit 1.1 s simulated, this job's "
                                   "estimate is 1.2 s simulated"),
            std::string::npos)
      << s.error_message();
  tenant.quotas.set_max_job_simulated_seconds(0);
  tenant.quotas.set_max_particles(1);  // fed particles count now
  s = CheckQuotas(tenant, JobCeilings{}, cost, sorting);
  EXPECT_NE(s.error_message().find("quota max_particles of tenant t: limit 1 particles at once"), std::string::npos)
      << s.error_message();
}

// A server ceiling holds for every tenant and names its flag.
TEST(JobQuotas, ServerCeilingsNameTheirFlag) {
  Tenant tenant;
  tenant.name = "t";
  const v1::Scenario sorting = LoadScenario("small_sorting.json");
  JobCeilings ceilings;
  ceilings.sphere_steps = 1000;
  const grpc::Status s = CheckQuotas(tenant, ceilings, CostOf(sorting), sorting);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(s.error_message().find("server limit --max-job-sphere-steps: 1000 sphere-steps, this job's estimate is"),
            std::string::npos)
      << s.error_message();
}

}  // namespace
}  // namespace sorter::server
