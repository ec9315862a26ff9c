#pragma once
// The DDS side of fcs_bridge: a reader per advertised channel whose listener only copies
// each sample's payload into the channel's TopicRing and calls `wake` (which must not
// block); everything else happens on the I/O thread. Create it before the node's health
// reporter (NodeContext::run): its fcs/health reader's type must be the topic's first.
#include <functional>
#include <memory>
#include <vector>

#include "channels.hpp"
#include "fcs/runtime/dds.hpp"
#include "topic_ring.hpp"

namespace fcs::bridge {

class DdsFeed {
 public:
  /// rings[i] feeds channels[i]; both outlive the feed.
  DdsFeed(runtime::Participant& p, const std::vector<Channel>& channels, std::vector<std::unique_ptr<TopicRing>>& rings,
          std::function<void()> wake);
  ~DdsFeed();

  struct Reader;

 private:
  std::function<void()> wake_;  // (before the readers: their listeners call it until they are gone)
  std::vector<std::unique_ptr<Reader>> readers_;
};

}  // namespace fcs::bridge
