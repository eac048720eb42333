#include "rpc/client_channel.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/client_interceptor.h>

#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

namespace sorter::rpc {
namespace {

namespace gx = grpc::experimental;

class BearerInterceptor final : public gx::Interceptor {
 public:
  explicit BearerInterceptor(std::string header) : header_(std::move(header)) {}
  void Intercept(gx::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(gx::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace("authorization", header_);
    }
    methods->Proceed();
  }

 private:
  const std::string header_;  // "Bearer <token>"
};

class BearerInterceptorFactory final : public gx::ClientInterceptorFactoryInterface {
 public:
  explicit BearerInterceptorFactory(const std::string& token) : header_("Bearer " + token) {}
  gx::Interceptor* CreateClientInterceptor(gx::ClientRpcInfo* /*info*/) override {
    return new BearerInterceptor(header_);
  }

 private:
  const std::string header_;
};

}  // namespace

bool ReadPemFile(const std::string& option, const std::string& path, std::string* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = option + ": cannot read " + path;
    return false;
  }
  std::stringstream text;
  text << in.rdbuf();
  *out = text.str();
  if (out->find("-----BEGIN") == std::string::npos) {
    *error = option + ": " + path + " is not a PEM file";
    return false;
  }
  return true;
}

bool MakeClientChannel(const ClientChannelOptions& options, const grpc::ChannelArguments& args,
                       std::shared_ptr<grpc::Channel>* channel, std::string* error) {
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    *error = "--tls-cert and --tls-key: give both (a client certificate and its key) or neither";
    return false;
  }
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  grpc::ChannelArguments channel_args = args;
  if (options.tls || !options.tls_ca.empty() || !options.tls_cert.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (!options.tls_ca.empty() && !ReadPemFile("--tls-ca", options.tls_ca, &ssl.pem_root_certs, error)) return false;
    if (!options.tls_cert.empty() && (!ReadPemFile("--tls-cert", options.tls_cert, &ssl.pem_cert_chain, error) ||
                                      !ReadPemFile("--tls-key", options.tls_key, &ssl.pem_private_key, error))) {
      return false;
    }
    credentials = grpc::SslCredentials(ssl);
    if (!options.tls_server_name.empty()) channel_args.SetSslTargetNameOverride(options.tls_server_name);
  }
  if (options.token.empty()) {
    *channel = grpc::CreateCustomChannel(options.target, credentials, channel_args);
    return true;
  }
  std::vector<std::unique_ptr<gx::ClientInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<BearerInterceptorFactory>(options.token));
  *channel = gx::CreateCustomChannelWithInterceptors(options.target, credentials, channel_args, std::move(interceptors));
  return true;
}

}  // namespace sorter::rpc
