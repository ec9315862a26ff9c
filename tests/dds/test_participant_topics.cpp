// Participant::topic: one type per topic in a participant, and a later request must fit the
// first (dds.hpp). A node that records the fcs/health it also writes needs the combined type
// (TypedWriteRawReadType) from the topic's first use; the other order must be refused, since a
// reader would otherwise be handed NodeHealth objects as RawSamples. One participant of its
// own, run in a private network namespace (tests/dds/CMakeLists.txt).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fcs/runtime/dds.hpp"
#include "healthPubSubTypes.h"
#include "raw_sample.hpp"
#include "sensorsPubSubTypes.h"

namespace {

using fcs::runtime::Participant;
using Combined = fcs::tools::TypedWriteRawReadType<fcs::msg::NodeHealthPubSubType>;
using Use = Participant::Use;

fcs::runtime::DdsOptions options() {
  fcs::runtime::DdsOptions o;
  o.profiles_file = FCS_TEST_PROFILES_FILE;
  o.domain = 231;
  o.name = "fcs_test_participant_topics";
  return o;
}

TEST(ParticipantTopic, TypedWriterGetsTheTopicCreatedForRawReadingFirst) {
  // GIVEN fcs/health created for a raw reader with the combined type
  Participant p(options());
  auto* raw = p.topic<Combined>("fcs/health", Use::kRead);
  // WHEN the node's health writer asks for it with NodeHealth's own type, THEN it gets that topic
  EXPECT_EQ(p.topic<fcs::msg::NodeHealthPubSubType>("fcs/health", Use::kWrite), raw);
  // and the same type fits again on either side
  EXPECT_EQ(p.topic<Combined>("fcs/health", Use::kRead), raw);
}

TEST(ParticipantTopic, RawReadingOfATopicCreatedTypedIsRefusedNamingTheTopic) {
  // GIVEN fcs/health created by a typed writer first
  Participant p(options());
  p.topic<fcs::msg::NodeHealthPubSubType>("fcs/health", Use::kWrite);
  // WHEN a raw reader asks for it, THEN refused, naming the topic and the remedy
  try {
    p.topic<Combined>("fcs/health", Use::kRead);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("topic fcs/health was created with the type"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TypedWriteRawReadType"), std::string::npos) << e.what();
  }
}

TEST(ParticipantTopic, TypedReaderOfACombinedTopicAndAnotherTypeAreRefused) {
  // GIVEN fcs/health created with the combined type
  Participant p(options());
  p.topic<Combined>("fcs/health", Use::kRead);
  // WHEN a typed reader asks for it (it would be handed RawSamples), THEN refused
  EXPECT_THROW(p.topic<fcs::msg::NodeHealthPubSubType>("fcs/health", Use::kRead), std::logic_error);
  // and a writer of another type is refused too
  EXPECT_THROW(p.topic<fcs::msg::SensorSamplePubSubType>("fcs/health", Use::kWrite), std::logic_error);
}

}  // namespace
