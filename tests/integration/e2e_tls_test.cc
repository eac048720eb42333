// TLS end to end (DESIGN.md §6): a throwaway CA, server and client certificate made with
// the `openssl` CLI at test time (EC P-256, valid 2 days, in a temp folder: nothing secret
// is committed), a real sorterd with --tls-cert/--tls-key, and clients with and without
// TLS. The first server also has --auth-config and a local worker, so a job runs through
// the production setup: the worker reaches sorterd over its Unix socket with its own token.
// The second requires client certificates (--tls-client-ca, mutual TLS) and has no local
// worker: a remote sorter-worker with its certificate and worker token runs the job.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "rpc/client_channel.h"
#include "server_process.h"
#include "tests/common/scenario_json.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::testing {
namespace {

// Runs `openssl ARGS` in dir; failures fail the test with openssl's output.
void OpenSsl(const std::string& dir, std::vector<std::string> args) {
  std::vector<std::string> argv = {"/bin/sh", "-c", "cd '" + dir + "' && exec " OPENSSL_PATH " \"$@\"", "openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string out;
  ASSERT_EQ(RunCommand(argv, &out), 0) << out;
}

// A self-signed CA: name.key and name.pem in dir.
void MakeCa(const std::string& dir, const std::string& name) {
  OpenSsl(dir, {"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
                name + ".key", "-out", name + ".pem", "-days", "2", "-subj", "/CN=sorter test " + name});
}

// A key and a certificate signed by the CA in dir, for `name` with the given extensions.
void MakeSignedCert(const std::string& dir, const std::string& name, const std::string& extensions) {
  std::ofstream(dir + "/" + name + ".ext") << extensions << "\n";
  OpenSsl(dir, {"req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
                name + ".key", "-out", name + ".csr", "-subj", "/CN=" + name});
  OpenSsl(dir, {"x509", "-req", "-in", name + ".csr", "-CA", "ca.pem", "-CAkey", "ca.key", "-CAcreateserial", "-out",
                name + ".pem", "-days", "2", "-extfile", name + ".ext"});
}

class TlsEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = MakeTempDir("sorter-tls");
    MakeCa(dir_, "ca");
    MakeCa(dir_, "other-ca");
    MakeSignedCert(dir_, "server", "subjectAltName=IP:127.0.0.1,DNS:localhost\nextendedKeyUsage=serverAuth");
    MakeSignedCert(dir_, "client", "extendedKeyUsage=clientAuth");
    std::string tenant_hash, worker_hash;
    ASSERT_EQ(RunCommand({SORTERD_PATH, "--hash-token", "tls-tenant-token"}, &tenant_hash), 0) << tenant_hash;
    ASSERT_EQ(RunCommand({SORTERD_PATH, "--hash-token", "tls-worker-token"}, &worker_hash), 0) << worker_hash;
    tenant_hash.resize(64);
    worker_hash.resize(64);
    std::ofstream(dir_ + "/auth.json") << R"({"tenants": [{"name": "acme", "tokenSha256": [")" << tenant_hash
                                       << R"("]}], "workers": [{"name": "remote", "tokenSha256": ")" << worker_hash
                                       << R"("}]})";
  }

  static std::string Path(const std::string& file) { return dir_ + "/" + file; }

  // A sorterd with TLS and auth; `mutual` requires client certificates signed by the CA.
  void StartServer(ServerProcess* server, int workers, bool mutual) {
    std::vector<std::string> args = {"--tls-cert", Path("server.pem"), "--tls-key", Path("server.key"),
                                     "--auth-config", Path("auth.json")};
    if (mutual) args.insert(args.end(), {"--tls-client-ca", Path("ca.pem")});
    server->set_extra_args(args);
    std::string error;
    const std::string data = MakeTempDir("sorter-tls-data");
    ASSERT_TRUE(server->Start(data, workers, &error)) << error;
  }

  // GetCapabilities over a channel made by rpc::MakeClientChannel (sorterctl's and
  // sorter-worker's), with the tenant token.
  grpc::Status Call(const std::string& address, rpc::ClientChannelOptions options) {
    options.target = address;
    options.token = "tls-tenant-token";
    std::shared_ptr<grpc::Channel> channel;
    std::string error;
    EXPECT_TRUE(rpc::MakeClientChannel(options, grpc::ChannelArguments(), &channel, &error)) << error;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    v1::Capabilities caps;
    return v1::SorterService::NewStub(channel)->GetCapabilities(&ctx, v1::GetCapabilitiesRequest(), &caps);
  }

  static std::string dir_;
};

std::string TlsEndToEnd::dir_;

TEST_F(TlsEndToEnd, TlsClientsWorkPlaintextIsRefusedAndALocalWorkerStillRunsJobs) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(StartServer(&server, 1, false));
  rpc::ClientChannelOptions tls;
  tls.tls_ca = Path("ca.pem");
  const grpc::Status ok = Call(server.address(), tls);
  EXPECT_TRUE(ok.ok()) << ok.error_message();
  const grpc::Status plain = Call(server.address(), rpc::ClientChannelOptions());
  EXPECT_EQ(plain.error_code(), grpc::StatusCode::UNAVAILABLE) << plain.error_message();
  rpc::ClientChannelOptions other_ca;
  other_ca.tls_ca = Path("other-ca.pem");  // a CA that never signed the server's certificate
  EXPECT_EQ(Call(server.address(), other_ca).error_code(), grpc::StatusCode::UNAVAILABLE);

  // sorterctl with --tls-ca and its token from the environment.
  std::string out;
  EXPECT_EQ(RunCommand({"/usr/bin/env", "SORTER_TOKEN=tls-tenant-token", SORTERCTL_PATH, "--server",
                        server.address(), "--tls-ca", Path("ca.pem"), "capabilities"},
                       &out),
            0)
      << out;

  // A job submitted over TLS runs on the local worker (Unix socket + worker token).
  v1::CreateJobRequest req;
  *req.mutable_spec()->mutable_scenario() =
      test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/small_adjustment.json");
  tls.target = server.address();
  tls.token = "tls-tenant-token";
  std::shared_ptr<grpc::Channel> channel;
  std::string error;
  ASSERT_TRUE(rpc::MakeClientChannel(tls, grpc::ChannelArguments(), &channel, &error)) << error;
  auto stub = v1::SorterService::NewStub(channel);
  v1::Job job;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->CreateJob(&ctx, req, &job).ok());
  }
  v1::WatchJobRequest watch;
  watch.set_id(job.id());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto reader = stub->WatchJob(&ctx, watch);
  while (reader->Read(&job)) {
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.error().message();
  EXPECT_EQ(server.Stop(), 0);
}

TEST_F(TlsEndToEnd, MutualTlsRefusesAClientWithoutACertificate) {
  ServerProcess server;
  ASSERT_NO_FATAL_FAILURE(StartServer(&server, 0, true));
  rpc::ClientChannelOptions no_cert;
  no_cert.tls_ca = Path("ca.pem");
  const grpc::Status refused = Call(server.address(), no_cert);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE) << refused.error_message();
  rpc::ClientChannelOptions with_cert = no_cert;
  with_cert.tls_cert = Path("client.pem");
  with_cert.tls_key = Path("client.key");
  const grpc::Status ok = Call(server.address(), with_cert);
  EXPECT_TRUE(ok.ok()) << ok.error_message();

  // A remote sorter-worker with its own certificate and worker token runs a job.
  with_cert.target = server.address();
  with_cert.token = "tls-tenant-token";
  std::shared_ptr<grpc::Channel> channel;
  std::string error;
  ASSERT_TRUE(rpc::MakeClientChannel(with_cert, grpc::ChannelArguments(), &channel, &error)) << error;
  auto stub = v1::SorterService::NewStub(channel);
  v1::CreateJobRequest req;
  *req.mutable_spec()->mutable_scenario() =
      test_util::LoadScenarioJson(std::string(SORTER_SCENARIO_DIR) + "/small_adjustment.json");
  v1::Job job;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->CreateJob(&ctx, req, &job).ok());
  }
  std::string out;
  EXPECT_EQ(RunCommand({"/usr/bin/timeout", "60", "/usr/bin/env", "SORTER_WORKER_TOKEN=tls-worker-token",
                        SORTER_WORKER_PATH, "--server", server.address(), "--tls-ca", Path("ca.pem"), "--tls-cert",
                        Path("client.pem"), "--tls-key", Path("client.key"), "--threads", "1", "--max-jobs", "1"},
                       &out),
            0)
      << out;
  grpc::ClientContext ctx;
  v1::GetJobRequest get;
  get.set_id(job.id());
  ASSERT_TRUE(stub->GetJob(&ctx, get, &job).ok());
  EXPECT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.error().message() << "\n" << out;
  EXPECT_EQ(server.Stop(), 0);
}

}  // namespace
}  // namespace sorter::testing
