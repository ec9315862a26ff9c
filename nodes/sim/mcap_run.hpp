#pragma once
// fcs_sim run --mcap FILE: the in-process run as an MCAP recording on the node set's topics
// and types (the same fastddsgen serialization, the same IDL schemas), so that one viewer
// opens a simulated run and a node-set recording alike. Each step k gives the samples the
// node set's nodes publish for k, stamped with sim time (log time = publish time =
// header.stamp_ns = the sample's time, ns); header.seq = k + 1, as each node's writer counts.
#include <cstdint>
#include <filesystem>
#include <memory>

#include "fcs/core/closed_loop.hpp"
#include "fcs/mcap/writer.hpp"

namespace fcs::sim {

class McapRunWriter {
 public:
  McapRunWriter(const std::filesystem::path& path, const mcap::WriterOptions& options);
  ~McapRunWriter();
  void write(const ClosedLoopSample& s);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fcs::sim
