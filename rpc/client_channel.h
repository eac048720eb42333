// The client side of the service's security (DESIGN.md §6), shared by sorterctl and
// sorter-worker: a channel that sends a bearer token on every call and, when configured,
// speaks TLS (optionally with a client certificate, for mutual TLS).
//
// The token is added by a client interceptor rather than by call credentials, because
// gRPC sends call credentials only over secure channels, and a token must also work over
// a plaintext loopback channel (sorterd's local workers, a server behind a TLS proxy).
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/support/channel_arguments.h>

#include <memory>
#include <string>

namespace sorter::rpc {

struct ClientChannelOptions {
  std::string target;           // HOST:PORT or unix:PATH
  std::string token;            // bearer token for every call; "" = none
  bool tls = false;             // TLS; implied by any tls_* file below
  std::string tls_ca;           // PEM of the CA that signed the server certificate; "" = system roots
  std::string tls_cert;         // PEM client certificate (mutual TLS); needs tls_key
  std::string tls_key;          // PEM private key of tls_cert
  std::string tls_server_name;  // name to check in the server certificate; "" = the target's host
};

// Reads a PEM file (certificate, key or CA bundle) given by `flag`; false with a message
// naming the flag when it cannot be read or holds no PEM block. sorterd uses it too.
bool ReadPemFile(const std::string& flag, const std::string& path, std::string* out, std::string* error);

// Builds the channel; false with a message naming the option on a bad file or combination.
bool MakeClientChannel(const ClientChannelOptions& options, const grpc::ChannelArguments& args,
                       std::shared_ptr<grpc::Channel>* channel, std::string* error);

}  // namespace sorter::rpc
