// The flight log's JSON encoding of link messages (issue 17): exact round trips for every message
// type, floats as their shortest text, non-finite values as null, every bad field named, and a
// JSON Schema that lists each field with its type, bound and unit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "logjson/logjson.h"
#include "protocol/all_structs.h"
#include "protocol/random_fill.h"

namespace vireo::logjson {
namespace {

using namespace vireo::protocol;
using protocol::testing::RandomFiller;

// Non-finite floats become finite and string bytes printable ASCII (what the agent sends), so a
// round trip can be compared with ==; null and non-UTF-8 bytes are tested on their own below.
struct Finite {
  template <class T>
  void operator()(const char*, T&& field, const char*, const char*) {
    fix(field);
  }
  template <class T>
  void fix(T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) v = T(1.5);
    } else if constexpr (Visitable<T>) {
      v.visit(*this);
    }
  }
  template <class T>
  void fix(Bounded<std::vector<T>> list) {
    if constexpr (Visitable<T>) {
      for (T& item : list.value) item.visit(*this);
    }
  }
  void fix(Bounded<std::string> s) {
    for (char& c : s.value) c = static_cast<char>(' ' + static_cast<unsigned char>(c) % 95);
  }
};

template <class T>
class LogJsonRoundTrip : public ::testing::Test {};
using Structs = protocol::testing::AllStructs;
TYPED_TEST_SUITE(LogJsonRoundTrip, Structs);

// Random values, often extreme (integer limits, denormals, the largest floats, full-length
// strings and lists), through the JSON text and back: equal, field for field.
TYPED_TEST(LogJsonRoundTrip, EveryValueReadsBackExactlyThroughTheText) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    TypeParam value{};
    RandomFiller(rng, false, /*max_sizes=*/trial % 3 == 0).fill(value);
    Finite().fix(value);
    const std::string text = dump(to_json(value));
    const auto back = from_json<TypeParam>(Json::parse(text));
    ASSERT_TRUE(back.ok()) << back.error() << "\n" << text;
    ASSERT_EQ(*back, value) << text;
  }
}

TYPED_TEST(LogJsonRoundTrip, TheSchemaNamesEveryFieldOfTheObject) {
  std::mt19937_64 rng(5);
  TypeParam value{};
  RandomFiller(rng, false, true).fill(value);
  Finite().fix(value);
  const Json j = to_json(value);
  const Json schema = json_schema<TypeParam>("T", "a message");
  ASSERT_EQ(schema["type"], "object");
  EXPECT_EQ(schema["required"].size(), j.size());
  for (const auto& [name, field] : j.items()) {
    ASSERT_TRUE(schema["properties"].contains(name)) << name;
    const Json& p = schema["properties"][name];
    EXPECT_FALSE(p["description"].template get<std::string>().empty()) << name;
    // The JSON value is of the type the schema says.
    const Json& type = p["type"];
    if (type == "integer") {
      EXPECT_TRUE(field.is_number_integer()) << name;
    } else if (type == "string") {
      EXPECT_TRUE(field.is_string()) << name;
      EXPECT_LE(field.template get<std::string>().size(),
                p["maxLength"].template get<std::size_t>())
          << name;
    } else if (type == "array") {
      EXPECT_TRUE(field.is_array()) << name;
      EXPECT_LE(field.size(), p["maxItems"].template get<std::size_t>()) << name;
    } else if (type == "object") {
      EXPECT_TRUE(field.is_object()) << name;
    } else {
      EXPECT_EQ(type, Json::array({"number", "null"})) << name;
      EXPECT_TRUE(field.is_number()) << name;
    }
  }
}

// The schemas and messages checked by an independent implementation: python3-jsonschema
// (Draft 2020-12) accepts 100 random messages of every type and refuses, for each, one with a
// string past its bound, one with an integer out of its range, and one with a field missing.
template <class T>
void write_samples(const std::filesystem::path& dir, const std::string& name) {
  std::ofstream(dir / (name + ".schema.json")) << dump(json_schema<T>("vireo." + name, name));
  std::ofstream good(dir / (name + ".good.jsonl")), bad(dir / (name + ".bad.jsonl"));
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    T value{};
    RandomFiller(rng, false, i % 4 == 0).fill(value);
    Finite().fix(value);
    good << dump(to_json(value)) << "\n";
  }
  const Json j = to_json(T{});
  Json missing = j;
  missing.erase(missing.begin().key());
  bad << dump(missing) << "\n";
  for (const auto& [key, field] : j.items()) {
    Json wrong = j;
    if (field.is_string()) wrong[key] = std::string(2000, 'x');
    if (field.is_number_integer()) wrong[key] = -1e30;
    if (wrong != j) bad << dump(wrong) << "\n";
  }
}

TEST(LogJson, AnIndependentValidatorAcceptsEveryMessageAndRefusesBadOnes) {
  const auto dir = std::filesystem::temp_directory_path() / "vireo-logjson-schemas";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_samples<Heartbeat>(dir, "Heartbeat");
  write_samples<AgentHealth>(dir, "AgentHealth");
  write_samples<CommandAck>(dir, "CommandAck");
  write_samples<VehicleState>(dir, "VehicleState");
  write_samples<TrackingState>(dir, "TrackingState");
  write_samples<AttitudeEstimate>(dir, "AttitudeEstimate");
  write_samples<StereoEstimate>(dir, "StereoEstimate");
  write_samples<SelectTemplate>(dir, "SelectTemplate");
  write_samples<ThumbnailInfo>(dir, "ThumbnailInfo");
  const std::string cmd = "python3 " VIREO_LOGJSON_VALIDATOR " " + dir.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("9 schemas"), std::string::npos) << out;
  EXPECT_NE(out.find("TrackingState: 100 good accepted"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

TEST(LogJson, FloatsAreWrittenAsTheirShortestText) {
  TrackingState t;
  t.u_px = 0.1f;
  t.v_px = 318.5f;
  t.match_score = 0.987654f;
  const std::string text = dump(to_json(t));
  EXPECT_NE(text.find("\"u_px\":0.1,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"v_px\":318.5,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"match_score\":0.987654,"), std::string::npos) << text;
}

TEST(LogJson, NonFiniteValuesAreNullAndReadBackAsNan) {
  StateEstimate e;
  e.roll_rad = std::numeric_limits<float>::quiet_NaN();
  e.pitch_rad = std::numeric_limits<float>::infinity();
  const Json j = to_json(e);
  EXPECT_TRUE(j["roll_rad"].is_null());
  EXPECT_TRUE(j["pitch_rad"].is_null());
  const auto back = from_json<StateEstimate>(Json::parse(dump(j)));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(std::isnan(back->roll_rad));
  EXPECT_TRUE(std::isnan(back->pitch_rad));
}

TEST(LogJson, BytesThatAreNotUtf8AreReplacedNotFatal) {
  CommandAck ack;
  ack.result = AckResult::rejected;
  ack.reason = "bad \xff\xfe byte";
  const std::string text = dump(to_json(ack));
  EXPECT_NE(text.find("\"reason\":\"bad \xef\xbf\xbd\xef\xbf\xbd byte\""), std::string::npos)
      << text;
}

TEST(LogJson, IntegersKeepAllSixtyFourBits) {
  TrackingState t;
  t.stamp_ns = std::numeric_limits<std::int64_t>::min();
  t.frame_sequence = std::numeric_limits<std::uint64_t>::max();
  const std::string text = dump(to_json(t));
  EXPECT_NE(text.find("\"stamp_ns\":-9223372036854775808"), std::string::npos) << text;
  EXPECT_NE(text.find("\"frame_sequence\":18446744073709551615"), std::string::npos) << text;
}

TEST(LogJson, EveryBadFieldIsNamed) {
  AgentHealth h;
  h.loops.resize(3);
  const Json good = to_json(h);
  auto error = [&](auto edit) {
    Json j = good;
    edit(j);
    const auto r = from_json<AgentHealth>(j);
    return r.ok() ? std::string("accepted") : r.error();
  };
  EXPECT_EQ(error([](Json& j) { j.erase("source"); }), "field 'source' is missing");
  EXPECT_EQ(error([](Json& j) { j["loops"][2].erase("name"); }),
            "field 'loops[2].name' is missing");
  EXPECT_EQ(error([](Json& j) { j["loops"][1]["rate_hz"] = "fast"; }),
            "field 'loops[1].rate_hz' is not a number");
  EXPECT_EQ(error([](Json& j) { j["loops"][0]["overruns"] = -1; }),
            "field 'loops[0].overruns': -1 is out of range");
  EXPECT_EQ(error([](Json& j) { j["loops"][0]["overruns"] = 1.5; }),
            "field 'loops[0].overruns' is not an integer");
  EXPECT_EQ(error([](Json& j) { j["source"] = std::string(65, 's'); }),
            "field 'source' is longer than 64 bytes");
  EXPECT_EQ(error([](Json& j) { j["loops"] = Json::array({}).dump(); }),
            "field 'loops' is not a list");
  EXPECT_EQ(error([](Json& j) {
              for (int i = 0; i < 17; ++i) j["loops"].push_back(j["loops"][0]);
            }),
            "field 'loops' has more than 16 entries");
  CommandAck ack;
  ack.result = AckResult::applied;
  Json j = to_json(ack);
  j["result"] = 9;
  EXPECT_EQ(from_json<CommandAck>(j).error(), "field 'result': unknown code 9");
}

TEST(LogJson, TheSchemaCarriesUnitsBoundsAndRanges) {
  const Json s = json_schema<TrackingState>("vireo.TrackingState", "tracking state");
  EXPECT_EQ(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(s["title"], "vireo.TrackingState");
  const Json& p = s["properties"];
  EXPECT_EQ(p["u_px"]["description"],
            "target centre, full-resolution pixels (coasting: predicted) [px]");
  EXPECT_EQ(p["state"]["type"], "integer");
  EXPECT_EQ(p["state"]["maximum"], 255);
  EXPECT_EQ(p["reason"]["maxLength"], 64);
  EXPECT_EQ(p["pan_rules"]["maxItems"], 64);
  EXPECT_EQ(p["pan_rules"]["items"]["maximum"], 255);
  const Json h = json_schema<AgentHealth>("vireo.AgentHealth", "health");
  EXPECT_EQ(h["properties"]["loops"]["items"]["type"], "object");
  EXPECT_TRUE(h["properties"]["loops"]["items"]["properties"].contains("rate_hz"));
}

}  // namespace
}  // namespace vireo::logjson
