// The message protocol of `cpwalk serve` (serve/include/cpwalk/serve/protocol.hpp): valid
// messages of every type, and every kind of bad input rejected with an error naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cpwalk/serve/messages.hpp"
#include "cpwalk/serve/protocol.hpp"

using namespace cpwalk;
using namespace cpwalk::serve;

namespace {

ParsedMessage parse(const std::string& s) { return parse_client_message(s, ProtocolLimits{}); }

void expect_rejected(const std::string& text, const std::string& fragment) {
  const ParsedMessage p = parse(text);
  EXPECT_FALSE(p.ok) << text;
  EXPECT_NE(p.error.find(fragment), std::string::npos) << text << " -> " << p.error;
}

}  // namespace

TEST(serve_protocol, EveryTypeParses) {
  const char* valid[] = {R"({"type":"command","vx":0.1,"vy":0,"wz":0.05,"seq":3})",
                         R"({"type":"push","ix":5,"iy":-2})",
                         R"({"type":"push","ix":5,"iy":-2,"duration":0.1})",
                         R"({"type":"pull","fx":10,"fy":0,"duration":2})",
                         R"({"type":"speed","factor":0.5})",
                         R"({"type":"pause","paused":true})",
                         R"({"type":"step"})",
                         R"({"type":"reset"})",
                         R"({"type":"save","seq":1})"};
  for (const char* v : valid) EXPECT_TRUE(parse(v).ok) << v << ": " << parse(v).error;
  const ParsedMessage c = parse(valid[0]);
  EXPECT_EQ(c.message.type, MessageType::kCommand);
  EXPECT_EQ(c.message.seq, 3);
  EXPECT_DOUBLE_EQ(c.message.command.vx, 0.1);
  EXPECT_DOUBLE_EQ(c.message.command.wz, 0.05);
  EXPECT_FALSE(c.clamped);
  const ParsedMessage p = parse(valid[2]);
  EXPECT_DOUBLE_EQ(p.message.impulse.x(), 5);
  EXPECT_DOUBLE_EQ(p.message.duration, 0.1);
  EXPECT_TRUE(parse(valid[5]).message.paused);
  EXPECT_EQ(to_string(MessageType::kPull), "pull");
}

TEST(serve_protocol, CommandsAreClampedToTheControllerLimits) {
  ProtocolLimits lim;
  const ParsedMessage p =
      parse_client_message(R"({"type":"command","vx":3,"vy":-1,"wz":0.1})", lim);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_TRUE(p.clamped);
  EXPECT_DOUBLE_EQ(p.message.command.vx, lim.velocity.vx);
  EXPECT_DOUBLE_EQ(p.message.command.vy, -lim.velocity.vy);
  EXPECT_DOUBLE_EQ(p.message.command.wz, 0.1);
}

TEST(serve_protocol, MalformedJsonIsRejected) {
  expect_rejected("", "malformed JSON");
  expect_rejected("{", "malformed JSON");
  expect_rejected(R"({"type":"command","vx":0.1)", "malformed JSON");
  expect_rejected(R"({"type":"command","vx":0.1}})", "malformed JSON");
  expect_rejected("\xff\xfe", "malformed JSON");
  expect_rejected(R"([1,2])", "expected a JSON object");
  expect_rejected(R"("command")", "expected a JSON object");
}

TEST(serve_protocol, OversizedMessagesAreRejected) {
  std::string big = R"({"type":"step","pad":")" + std::string(kMaxMessageBytes, 'x') + "\"}";
  expect_rejected(big, "limit is 4096");
  std::string nested(3000, '[');  // under the limit, deep: rejected without recursion trouble
  expect_rejected(nested, "malformed JSON");
}

TEST(serve_protocol, NonFiniteNumbersAreRejected) {
  expect_rejected(R"({"type":"command","vx":NaN})", "malformed JSON");
  expect_rejected(R"({"type":"command","vx":Infinity})", "malformed JSON");
  expect_rejected(R"({"type":"command","vx":1e999})", "malformed JSON");
  expect_rejected(R"({"type":"push","ix":-1e400,"iy":0})", "malformed JSON");
}

TEST(serve_protocol, UnknownTypesAndFieldsAreRejected) {
  expect_rejected(R"({"type":"teleport","x":1})", "unknown message type \"teleport\"");
  expect_rejected(R"({"vx":0.1})", "missing field \"type\"");
  expect_rejected(R"({"type":7})", "missing field \"type\"");
  expect_rejected(R"({"type":"command","vx":0.1,"vz":1})", "unknown field \"vz\"");
  expect_rejected(R"({"type":"step","paused":true})", "unknown field \"paused\"");
}

TEST(serve_protocol, WrongTypesAndMissingFieldsAreRejected) {
  expect_rejected(R"({"type":"command"})", "missing field \"vx\"");
  expect_rejected(R"({"type":"command","vx":"fast"})", "expected a number, got string");
  expect_rejected(R"({"type":"pause","paused":1})", "expected true or false");
  expect_rejected(R"({"type":"pull","fx":1,"fy":1})", "missing field \"duration\"");
  expect_rejected(R"({"type":"speed","factor":null})", "expected a number, got null");
}

TEST(serve_protocol, OutOfRangeValuesAreRejected) {
  expect_rejected(R"({"type":"speed","factor":10})", "\"factor\" = 10");
  expect_rejected(R"({"type":"speed","factor":0})", "expected a number in [0.1, 4]");
  expect_rejected(R"({"type":"command","vx":11})", "\"vx\" = 11");
  expect_rejected(R"({"type":"push","ix":41,"iy":0})", "\"ix\" = 41");
  expect_rejected(R"({"type":"push","ix":30,"iy":30})", "impulse |(ix, iy)|");
  expect_rejected(R"({"type":"push","ix":1,"iy":0,"duration":-1})", "\"duration\" = -1");
  expect_rejected(R"({"type":"pull","fx":1,"fy":1,"duration":60})", "\"duration\" = 60");
  expect_rejected(R"({"type":"step","seq":-4})", "\"seq\" = -4");
}

TEST(serve_protocol, ErrorAndStateJsonAreValidJson) {
  const auto e = nlohmann::json::parse(error_json("bad \"thing\"\n\xff", 7));
  EXPECT_EQ(e["type"], "error");
  EXPECT_EQ(e["seq"], 7);
  LiveFrame f;
  f.com = Vec3(kNaN, 1.0, 0.5);  // never NaN on the wire
  f.geom_poses = {1, 2, 3, 1, 0, 0, 0};
  const auto s = nlohmann::json::parse(state_json(f, LoopStatus{}));
  EXPECT_EQ(s["type"], "state");
  EXPECT_EQ(s["com"][0], 0.0);
  EXPECT_EQ(s["geoms"].size(), 7u);
  Scene scene;
  scene.geoms.push_back(GeomInfo{"box", {0.1, 0.2, 0.3}, {1, 0, 0, 1}});
  const auto h = nlohmann::json::parse(hello_json(scene, ProtocolLimits{}, 3, "live"));
  EXPECT_EQ(h["client"], 3);
  EXPECT_EQ(h["scene"]["geoms"][0]["type"], "box");
  EXPECT_DOUBLE_EQ(h["limits"]["vx"].get<double>(), VelocityLimits{}.vx);
}
