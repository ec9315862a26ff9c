// fcs_bridge's pure parts (label unit), no socket and no DDS participant: a client's bounded
// send queue and its drop counts, the per-topic rate limit, the listener->I/O ring, request
// targets, subprotocol choice, client operations, the binary frame heads, the node events,
// the web directory's confinement, and the JSON channels against the generated field table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "channels.hpp"
#include "fcs/msg/fields.hpp"
#include "fcs/runtime/field_json.hpp"
#include "fcs/runtime/topics.hpp"
#include "node_watch.hpp"
#include "protocol.hpp"
#include "rate_limit.hpp"
#include "request_target.hpp"
#include "send_queue.hpp"
#include "topic_ring.hpp"
#include "web_files.hpp"

using namespace fcs;
using namespace fcs::bridge;
namespace fs = std::filesystem;

namespace {

Frame data(std::uint32_t channel, const std::string& body) {
  Frame f;
  f.channel = channel;
  f.body = std::make_shared<const std::string>(body);
  return f;
}
Frame control(const std::string& body) {
  Frame f = data(0, body);
  f.binary = false;
  f.droppable = false;
  return f;
}

}  // namespace

TEST(SendQueue, AFullQueueDropsTheOldestDataFrameAndCountsItByChannel) {
  SendQueue q(3);
  q.push(data(1, "a"));
  q.push(control("info"));
  q.push(data(2, "b"));
  q.push(data(1, "c"));
  q.push(data(2, "d"));  // 4th data frame: "a" goes
  q.push(data(1, "e"));  // "b" goes
  EXPECT_EQ(q.droppedTotal(), 2u);
  EXPECT_EQ(q.dropped().at(1), 1u);
  EXPECT_EQ(q.dropped().at(2), 1u);
  std::vector<std::string> order;
  while (!q.empty()) order.push_back(*q.pop().body);
  EXPECT_EQ(order, (std::vector<std::string>{"info", "c", "d", "e"}));  // the control frame stays, in order
}

TEST(SendQueue, ControlFramesAreNeverDroppedButTooManyMeanTheClientReadsNothing) {
  SendQueue q(1);
  for (std::size_t i = 0; i < SendQueue::kMaxControlFrames; ++i) q.push(control("s"));
  EXPECT_FALSE(q.overflowed());
  q.push(data(3, "x"));
  q.push(data(3, "y"));
  EXPECT_EQ(q.droppedTotal(), 1u);
  q.push(control("s"));
  EXPECT_TRUE(q.overflowed());
  EXPECT_EQ(q.size(), SendQueue::kMaxControlFrames + 2);
}

TEST(RateLimit, A200HzTopicLimitedTo50HzPassesEveryFourthSampleDespiteJitter) {
  RateLimit limit(50.0);
  int passed = 0;
  for (int i = 0; i < 2000; ++i) {  // 10 s at 200 Hz, +-0.4 ms jitter
    const std::int64_t t = i * 5'000'000LL + ((i * 7919) % 9 - 4) * 100'000LL;
    passed += limit.pass(t);
  }
  EXPECT_EQ(passed, 500);
  RateLimit none;
  EXPECT_FALSE(none.limited());
  EXPECT_TRUE(none.pass(0) && none.pass(0));
}

TEST(RateLimit, AfterAPauseTheNextSamplePassesAndTheGridRestarts) {
  RateLimit limit(10.0);
  EXPECT_TRUE(limit.pass(0));
  EXPECT_FALSE(limit.pass(50'000'000));
  EXPECT_TRUE(limit.pass(5'000'000'000));
  EXPECT_FALSE(limit.pass(5'050'000'000));
  EXPECT_TRUE(limit.pass(5'100'000'000));
}

TEST(RateLimit, APublisherClockSteppedBackStartsANewGridAtOnce) {
  RateLimit limit(50.0);
  EXPECT_TRUE(limit.pass(10'000'000'000));
  EXPECT_FALSE(limit.pass(10'005'000'000));
  EXPECT_TRUE(limit.pass(9'000'000'000));  // a second back: not held off for a second
  EXPECT_FALSE(limit.pass(9'005'000'000));
  EXPECT_TRUE(limit.pass(9'020'000'000));
}

TEST(TopicRing, TakesInOrderAndOverwritesTheOldestWhenTheReaderIsBehind) {
  TopicRing ring(3, 16);
  for (std::uint8_t i = 0; i < 5; ++i) ring.push(&i, 1, 100 + i, i);
  EXPECT_EQ(ring.overwritten(), 2u);
  std::vector<Sample> out;
  ASSERT_EQ(ring.take(out), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(out[k].bytes, std::vector<std::uint8_t>{static_cast<std::uint8_t>(k + 2)});
    EXPECT_EQ(out[k].stamp_ns, 102 + k);
  }
  EXPECT_EQ(ring.take(out), 0u);
  const std::uint8_t b = 9;
  ring.push(&b, 1, 1, 1);
  ASSERT_EQ(ring.take(out), 1u);
  EXPECT_EQ(out[0].bytes[0], 9);
}

TEST(RequestTarget, SplitsThePathAndDecodesTheQuery) {
  const auto t = parseTarget("/?encoding=json&token=a%2Bb+c&&flag");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->path, "/");
  EXPECT_EQ(t->query.at("encoding"), "json");
  EXPECT_EQ(t->query.at("token"), "a+b c");
  EXPECT_EQ(t->query.at("flag"), "");
  EXPECT_EQ(parseTarget("/js/%2e%2e/x")->path, "/js/../x");  // (web_files refuses the "..")
  EXPECT_FALSE(parseTarget("http://host/"));
  EXPECT_FALSE(parseTarget("/a%2"));
  EXPECT_FALSE(parseTarget("/?t=%zz"));
}

TEST(Protocol, ChoosesTheFirstOfferedSubprotocolItSpeaks) {
  EXPECT_EQ(chooseSubprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(chooseSubprotocol("chat, foxglove.sdk.v1 ,foxglove.websocket.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(chooseSubprotocol("chat"), "");
  EXPECT_EQ(chooseSubprotocol(""), "");
  EXPECT_EQ(chooseSubprotocol("foxglove.websocket.v2"), "");
}

TEST(Protocol, ClientOperationsParsedOrRefusedNamingWhatIsWrong) {
  ClientOp op = parseClientOp(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":3},{"id":8,"channelId":4}]})");
  ASSERT_EQ(op.kind, ClientOp::Kind::kSubscribe) << op.error;
  EXPECT_EQ(op.subscribe, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{7, 3}, {8, 4}}));
  op = parseClientOp(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  ASSERT_EQ(op.kind, ClientOp::Kind::kUnsubscribe);
  EXPECT_EQ(op.unsubscribe, std::vector<std::uint32_t>{7});

  const auto error = [](const std::string& text) {
    const ClientOp e = parseClientOp(text);
    EXPECT_EQ(e.kind, ClientOp::Kind::kError) << text;
    return e.error;
  };
  EXPECT_NE(error("{not json").find("malformed JSON"), std::string::npos);
  EXPECT_NE(error(R"({"op":"advertise"})").find("unknown op 'advertise'"), std::string::npos);
  EXPECT_NE(error(R"({"op":"advertise"})").find("subscribe"), std::string::npos);  // what is allowed
  EXPECT_NE(error(R"([1,2])").find("'op'"), std::string::npos);
  EXPECT_NE(error(R"({"op":"subscribe"})").find("'subscriptions'"), std::string::npos);
  EXPECT_NE(error(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]})").find("'id'"), std::string::npos);
  EXPECT_NE(error(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})").find("'channelId'"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"unsubscribe","subscriptionIds":["a"]})").find("subscriptionIds"), std::string::npos);
}

TEST(Protocol, BinaryHeadsAreLittleEndian) {
  Frame f;
  messageDataHead(f, 0x04030201u, 0x0c0b0a0908070605ull);
  ASSERT_EQ(f.head_size, 13u);
  for (int i = 0; i < 13; ++i) EXPECT_EQ(f.head[i], i == 0 ? 1 : i) << i;
  const Frame t = timeFrame(0x0807060504030201ull);
  ASSERT_EQ(t.head_size, 9u);
  EXPECT_EQ(t.head[0], 2);
  for (int i = 1; i < 9; ++i) EXPECT_EQ(t.head[i], i);
}

TEST(Protocol, AdvertiseCarriesBothSchemaKindsAndStatusItsLevel) {
  const std::vector<Channel> channels = makeChannels({"fcs/estimate"});
  const auto cdr = nlohmann::json::parse(advertiseJson(channels, Encoding::kCdr));
  ASSERT_EQ(cdr["channels"].size(), 1u);
  const auto& c = cdr["channels"][0];
  EXPECT_EQ(c["id"], 5);  // its place in kTopicTable + 1
  EXPECT_EQ(c["topic"], "fcs/estimate");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaEncoding"], "omgidl");
  EXPECT_EQ(c["schemaName"], "fcs::msg::StateEstimate");
  EXPECT_NE(c["schema"].get<std::string>().find("struct StateEstimate"), std::string::npos);
  EXPECT_EQ(c["schema"].get<std::string>().find("#include"), std::string::npos);
  const auto json = nlohmann::json::parse(advertiseJson(channels, Encoding::kJson));
  EXPECT_EQ(json["channels"][0]["encoding"], "json");
  EXPECT_EQ(json["channels"][0]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(nlohmann::json::parse(json["channels"][0]["schema"].get<std::string>())["type"], "object");
  const auto status = nlohmann::json::parse(statusJson(StatusLevel::kWarning, "m\xff", "x"));
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["level"], 1);
  EXPECT_EQ(status["id"], "x");
}

TEST(Channels, EveryTopicOnceInTableOrderAndUnknownTopicsNamed) {
  const std::vector<Channel> all = makeChannels({});
  ASSERT_EQ(all.size(), std::size(runtime::kTopicTable));
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].id, i + 1);
    EXPECT_EQ(all[i].topic, runtime::kTopicTable[i].name);
  }
  const std::vector<Channel> two = makeChannels({"fcs/health", "fcs/actuators/command"});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].topic, "fcs/actuators/command");  // table order
  try {
    makeChannels({"fcs/nope"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fcs/nope'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("fcs/estimate"), std::string::npos);
  }
}

TEST(FieldJson, KeysAreTheFieldTableInOrderAndValuesAsEchoShowsThem) {
  msg::ActuatorCommand m;
  m.header().seq(18446744073709551615ull);
  m.header().step(-3);
  m.delta_cmd_rad({0.1, std::numeric_limits<double>::quiet_NaN(), -2.5e-300});
  m.mode(msg::MODE_HOLD_TRIM);
  const nlohmann::ordered_json j = runtime::toJson(m);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  std::vector<std::string> names;
  for (const auto& f : msg::fieldTable<msg::ActuatorCommand>()) names.push_back(f.name);
  EXPECT_EQ(keys, names);
  EXPECT_EQ(j["header.seq"].get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_EQ(j["header.step"].get<std::int64_t>(), -3);
  EXPECT_EQ(j["delta_cmd_rad[0]"].get<double>(), 0.1);
  EXPECT_TRUE(j["delta_cmd_rad[1]"].is_null());
  EXPECT_EQ(j["mode"], "MODE_HOLD_TRIM");
  // The text round-trips every double exactly.
  EXPECT_EQ(nlohmann::json::parse(runtime::toJsonText(m))["delta_cmd_rad[2]"].get<double>(), -2.5e-300);

  msg::NodeHealth h;
  h.node("fcs_ekf_node");
  h.state(msg::NODE_DEGRADED);
  const auto hj = runtime::toJson(h);
  EXPECT_EQ(hj["node"], "fcs_ekf_node");
  EXPECT_EQ(hj["state"], "NODE_DEGRADED");
}

TEST(FieldJson, TheSchemaRequiresEveryFieldWithItsKind) {
  const nlohmann::ordered_json s = runtime::jsonSchema<msg::ControllerStatus>();
  std::vector<std::string> names;
  for (const auto& f : msg::fieldTable<msg::ControllerStatus>()) names.push_back(f.name);
  EXPECT_EQ(runtime::jsonSchema<msg::StateEstimate>()["properties"]["valid"]["type"], "boolean");
  EXPECT_EQ(s["required"].get<std::vector<std::string>>(), names);
  EXPECT_EQ(s["properties"].size(), names.size());
  EXPECT_EQ(s["properties"]["header.seq"]["type"], "integer");
  EXPECT_EQ(s["properties"]["saturated"]["type"], "integer");  // (a bit mask)
  EXPECT_EQ(s["properties"]["mode"]["enum"], nlohmann::ordered_json::array({"MODE_NOMINAL", "MODE_DEGRADED_RAW", "MODE_HOLD_TRIM",
                                                                                "MODE_DEGRADED_SENSOR"}));
  EXPECT_EQ(s["properties"]["t_s"]["type"], nlohmann::ordered_json::array({"number", "null"}));
  EXPECT_EQ(s["title"], "fcs::msg::ControllerStatus");
}

TEST(FieldJson, AChannelConvertsItsCdrPayloadAsToJsonDoes) {
  msg::StateEstimate m;
  m.header().seq(42);
  m.header().stamp_ns(1'700'000'000'123'456'789ull);
  m.t_s(1.25);
  msg::StateEstimatePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&m, &payload));
  const std::vector<Channel> channels = makeChannels({"fcs/estimate"});
  EXPECT_EQ(channels[0].to_json(payload.data, payload.length), runtime::toJsonText(m));
  EXPECT_EQ(channels[0].to_json(payload.data, 10), "");  // cut: does not decode
}

TEST(NodeWatch, NodesSeenLostAfterOneSecondBackAndModeChanges) {
  NodeWatch w(1'000'000'000);
  auto e = w.health("fcs_ekf_node", 2, 0);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].id, "node-seen:fcs_ekf_node");
  EXPECT_TRUE(w.health("fcs_ekf_node", 2, 100'000'000).empty());
  EXPECT_TRUE(w.check(1'100'000'000).empty());  // 1.0 s since the last: not yet
  e = w.check(1'100'000'001);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].level, StatusLevel::kError);
  EXPECT_NE(e[0].message.find("fcs_ekf_node lost"), std::string::npos);
  EXPECT_TRUE(w.check(5'000'000'000).empty());  // once
  e = w.health("fcs_ekf_node", 2, 6'000'000'000);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].id, "node-back:fcs_ekf_node");
  e = w.health("fcs_ekf_node", 3, 6'100'000'000);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].level, StatusLevel::kWarning);
  EXPECT_NE(e[0].message.find("NODE_RUNNING -> NODE_DEGRADED"), std::string::npos);

  ASSERT_TRUE(w.mode(0));
  EXPECT_FALSE(w.mode(0));
  const auto m = w.mode(2);
  ASSERT_TRUE(m);
  EXPECT_NE(m->message.find("MODE_NOMINAL -> MODE_HOLD_TRIM"), std::string::npos);
}

TEST(WebFiles, ServesTheWebDirAndTheChartLibraryAndNothingElse) {
  const fs::path root = fs::temp_directory_path() / ("fcs_bridge_web_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "web" / "js");
  fs::create_directories(root / "lib");
  std::ofstream(root / "web" / "index.html") << "i";
  std::ofstream(root / "web" / "js" / "app.js") << "a";
  std::ofstream(root / "lib" / "dygraph.min.js") << "d";
  std::ofstream(root / "secret.txt") << "s";
  fs::create_symlink(root / "secret.txt", root / "web" / "leak.txt");
  const WebFiles files{root / "web", root / "lib"};
  EXPECT_EQ(files.resolve("/"), fs::canonical(root / "web" / "index.html"));
  EXPECT_EQ(files.resolve("/js/app.js"), fs::canonical(root / "web" / "js" / "app.js"));
  EXPECT_EQ(files.resolve("/js/dygraph.min.js"), fs::canonical(root / "lib" / "dygraph.min.js"));
  EXPECT_FALSE(files.resolve("/../secret.txt"));
  EXPECT_FALSE(files.resolve("/js/../../secret.txt"));
  EXPECT_FALSE(files.resolve("/leak.txt"));  // a symlink out of the web dir
  EXPECT_FALSE(files.resolve("/js\\app.js"));
  EXPECT_FALSE(files.resolve("/nope.html"));
  EXPECT_FALSE(files.resolve("/js/dygraph.nope.js"));
  EXPECT_EQ(contentType("a.html"), "text/html; charset=utf-8");
  EXPECT_EQ(contentType("a.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(contentType("a.css"), "text/css; charset=utf-8");
  EXPECT_EQ(contentType("a.png"), "image/png");
  EXPECT_EQ(contentType("a.svg"), "image/svg+xml");
  EXPECT_EQ(contentType("a.json"), "application/json");
  EXPECT_EQ(contentType("a.bin"), "application/octet-stream");
  fs::remove_all(root);
}
