// The system as written: which graphs run in which processes on which machines, with their
// arguments and restart policy (format: docs/deployment.md, "System files and plexus launch").
// system_xml.h reads it; system_check.h checks it with its graphs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "graph/graph_spec.h"
#include "plexus/time.h"

namespace plexus::launch {

using graph::Diagnostic;
using graph::SourceLocation;

enum class RestartPolicy { kNever, kOnFailure, kAlways };

struct MachineSpec {
  std::string name;
  std::string address;  // for the reader and the tools; launch matches machines by name
  SourceLocation where;
};

struct ArgumentSpec {
  std::string value;
  SourceLocation where;
};

struct ProcessSpec {
  std::string name;
  std::string machine;     // empty when the system names no machines
  std::string graph_file;  // resolved against the system file's directory
  SourceLocation graph_where;
  std::string host;  // a host part of a partitioned graph (`plexus run --host`); empty: all of it
  // The DDS Security enclave (launch/keystore.h, EnclaveOf); empty: its graph's, else the default.
  std::string enclave;
  SourceLocation enclave_where;
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 5;
  TimeNs restart_delay_ns = 1'000'000'000;
  TimeNs stop_timeout_ns = 5'000'000'000;
  std::vector<ArgumentSpec> args;  // the system's own <arg>s first, then the process'
  SourceLocation where;
};

struct SystemSpec {
  std::string name;
  std::string file;
  SourceLocation where;
  std::optional<int> domain_id;  // given to every process as --domain
  std::vector<MachineSpec> machines;
  std::vector<ProcessSpec> processes;  // in file order: the start order
};

const char* RestartPolicyName(RestartPolicy policy);

}  // namespace plexus::launch
