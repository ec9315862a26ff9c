#pragma once
// A client's bounded send queue: the frames waiting for its socket. Data frames (messages
// of a topic, the clock) beyond the bound push out the oldest data frame waiting, which is
// counted against its channel: a slow or stalled client loses the oldest samples, never
// delays anyone, and keeps getting the newest. Control frames (serverInfo, advertise,
// status) are never dropped; a client that lets more than kMaxControlFrames of them pile
// up is not reading at all, and the caller closes it (overflowed()).
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>

namespace fcs::bridge {

/// One WebSocket message: an optional small binary head (a MessageData's opcode,
/// subscription id and timestamp, different per client) and a body shared by every client.
struct Frame {
  bool binary = true;
  bool droppable = true;                  ///< data (true) or control (false)
  std::uint32_t channel = 0;              ///< the channel of a data frame (0: the clock)
  std::array<std::uint8_t, 13> head{};    ///< the first head_size bytes are sent before body
  std::size_t head_size = 0;
  std::shared_ptr<const std::string> body;
  std::int64_t arrival_ns = 0;            ///< a data frame's: when its sample came from DDS (monotonic)
};

class SendQueue {
 public:
  static constexpr std::size_t kMaxControlFrames = 256;

  /// capacity: data frames that may wait (at least 1).
  explicit SendQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

  /// Queues f; a data frame over the bound drops the oldest waiting data frame (counted).
  void push(Frame f) {
    if (f.droppable && data_frames_ >= capacity_) dropOldestData();
    if (f.droppable) ++data_frames_;
    else ++control_frames_;
    frames_.push_back(std::move(f));
  }
  bool empty() const { return frames_.empty(); }
  std::size_t size() const { return frames_.size(); }
  /// The next frame to send, taken out of the queue (call when !empty()).
  Frame pop() {
    Frame f = std::move(frames_.front());
    frames_.pop_front();
    if (f.droppable) --data_frames_;
    else --control_frames_;
    return f;
  }
  /// Control frames pile up: the client reads nothing.
  bool overflowed() const { return control_frames_ > kMaxControlFrames; }
  /// Data frames dropped so far, by channel.
  const std::map<std::uint32_t, std::uint64_t>& dropped() const { return dropped_; }
  std::uint64_t droppedTotal() const { return dropped_total_; }

 private:
  void dropOldestData() {
    for (auto it = frames_.begin(); it != frames_.end(); ++it) {
      if (!it->droppable) continue;
      ++dropped_[it->channel];
      ++dropped_total_;
      --data_frames_;
      frames_.erase(it);
      return;
    }
  }

  const std::size_t capacity_;
  std::deque<Frame> frames_;
  std::size_t data_frames_ = 0, control_frames_ = 0;
  std::map<std::uint32_t, std::uint64_t> dropped_;
  std::uint64_t dropped_total_ = 0;
};

}  // namespace fcs::bridge
