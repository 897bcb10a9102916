#include <catch2/catch.hpp>

#include "core/json_doc.h"
#include "support/test_networks.h"

using namespace pipeclimb;
using namespace pipeclimb::network;
using pipeclimb::testing::NetworkJson;
using pipeclimb::testing::ParseNetwork;

namespace {
// The InputError a network text raises.
InputError ErrorOf(const std::string& text) {
  try {
    ParseNetwork(text);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no error for: " << text);
  throw;
}
}  // namespace

TEST_CASE("JSON values keep their line and column", "[network][json]") {
  const std::string text =
      "{\n  \"a\": 1,\n  \"b\": [true,\n        \"x\"],\n  \"c\": {\"d\": -2.5e3}\n}";
  JsonDoc doc = JsonDoc::Parse(text, "t.json");
  CHECK(doc.LocOf("/a").line == 2);
  CHECK(doc.LocOf("/a").column == 8);
  CHECK(doc.LocOf("/b/0").line == 3);
  CHECK(doc.LocOf("/b/0").column == 9);
  CHECK(doc.LocOf("/b/1").line == 4);
  CHECK(doc.LocOf("/b/1").column == 9);
  CHECK(doc.LocOf("/c/d").line == 5);
  CHECK(doc.LocOf("/c/d").column == 14);
  CHECK(doc.LocOf("/c/missing").column == 8);  // nearest ancestor
  CHECK(doc.root()["c"]["d"] == -2500.0);
}

TEST_CASE("JSON syntax errors and duplicate keys are located", "[network][json]") {
  try {
    JsonDoc::Parse("{\n  \"a\": 1,\n  \"b\": tru\n}", "bad.json");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.loc().line == 3);
    CHECK_THAT(e.what(), Catch::StartsWith("bad.json:3:") && Catch::Contains("syntax error"));
  }
  try {
    JsonDoc::Parse("{\"a\": 1,\n \"a\": 2}", "dup.json");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.loc().line == 2);
    CHECK(e.loc().column == 2);
    CHECK_THAT(e.what(), Catch::Contains("duplicate key \"a\""));
  }
  CHECK_THROWS_WITH(JsonDoc::Parse("", "empty.json"), Catch::Contains("empty.json"));
  CHECK_THROWS_WITH(JsonDoc::Parse("{\"x\": 1e400}", "big.json"),
                    Catch::StartsWith("big.json:1:7: x: 1e400 is out of range"));
}

TEST_CASE("Validation errors name the field, the value and what is allowed", "[network]") {
  auto e = ErrorOf(NetworkJson(R"([{"type": "pipe", "length_mm": 100},
    {"type": "elbow", "angle_deg": 60, "toward": "+x"}])"));
  CHECK(e.field() == "route[1].angle_deg");
  CHECK(e.loc().line == 2);
  CHECK_THAT(e.message(), Catch::Contains("60") && Catch::Contains("45, 90, 180"));

  e = ErrorOf(NetworkJson(R"([{"type": "pipe", "length_mm": -5}])"));
  CHECK(e.field() == "route[0].length_mm");
  CHECK_THAT(e.message(), Catch::Contains("-5") && Catch::Contains("[0.01, 1000000]"));

  e = ErrorOf(NetworkJson(R"([{"type": "pipe", "length_mm": "100"}])"));
  CHECK_THAT(e.message(), Catch::Contains("expected a number"));

  e = ErrorOf(NetworkJson(R"([{"type": "pipe"}])"));
  CHECK(e.field() == "route[0]");
  CHECK_THAT(e.message(), Catch::Contains("missing field \"length_mm\""));

  e = ErrorOf(NetworkJson(R"([{"type": "valve"}])"));
  CHECK(e.field() == "route[0].type");
  CHECK_THAT(e.message(), Catch::Contains("\"valve\"") && Catch::Contains("\"elbow\""));

  e = ErrorOf(NetworkJson(R"([{"type": "pipe", "lenght_mm": 100}])"));
  CHECK(e.field() == "route[0].lenght_mm");
  CHECK_THAT(e.message(), Catch::Contains("unknown field"));

  e = ErrorOf(
      NetworkJson(R"([{"type": "pipe", "length_mm": 100}])", R"({"nps": "11", "schedule": "40"})"));
  CHECK(e.field() == "pipe.nps");
  CHECK_THAT(e.message(), Catch::Contains("10, 12"));

  e = ErrorOf(
      NetworkJson(R"([{"type": "pipe", "length_mm": 100}])", R"({"nps": "10", "schedule": "41"})"));
  CHECK(e.field() == "pipe.schedule");

  e = ErrorOf(
      NetworkJson(R"([{"type": "bend", "angle_deg": 90, "radius_mm": 100, "toward": "+x"}])"));
  CHECK(e.field() == "route[0].radius_mm");
  CHECK_THAT(e.message(), Catch::Contains("bore radius"));

  e = ErrorOf(NetworkJson(R"([])"));
  CHECK(e.field() == "route");
  CHECK_THAT(e.message(), Catch::Contains("empty"));

  e = ErrorOf(NetworkJson(R"([{"type": "cap"}, {"type": "pipe", "length_mm": 10}])"));
  CHECK(e.field() == "route[1]");
  CHECK_THAT(e.message(), Catch::Contains("cap"));

  e = ErrorOf(NetworkJson(R"([{"type": "bend", "angle_deg": 30, "radius_d": 3, "toward": "+x"}])",
                          R"({"id_mm": 276})"));
  CHECK(e.field() == "route[0].radius_d");
}

TEST_CASE("B16.9 dimensions are taken for the pipe's NPS", "[network]") {
  Network net = ParseNetwork(NetworkJson(R"([
    {"type": "elbow", "angle_deg": 90, "toward": "+x"},
    {"type": "elbow", "angle_deg": 90, "radius": "short", "toward": "+z"},
    {"type": "elbow", "angle_deg": 45, "toward": "+y"},
    {"type": "elbow", "angle_deg": 180, "toward": "-y"},
    {"type": "bend", "angle_deg": 30, "radius_d": 3, "toward": "+x"},
    {"type": "reducer", "kind": "concentric", "to": {"nps": "8", "schedule": "40"}},
    {"type": "tee", "branch_toward": "+z"},
    {"type": "cap"}])"));
  const auto& f = net.fittings;
  CHECK(f[0].arc()->radius_mm == 381);
  CHECK(f[1].arc()->radius_mm == 254);
  CHECK(f[2].arc()->radius_mm == 381);  // a 45° elbow has the 90° elbow's radius
  CHECK(f[3].arc()->radius_mm == 381);  // return: O / 2 = 762 / 2
  CHECK(f[4].arc()->radius_mm == Approx(3 * 10 * 25.4));
  CHECK(f[5].get<Reducer>()->length_mm == 178);  // H, NPS 10 large end
  CHECK(f[5].pipe_out.id_mm == Approx(219.075 - 2 * 8.179).margin(1e-3));
  CHECK(f[6].get<Tee>()->center_to_end_mm == 178);  // NPS 8 tee C (after the reducer)
  CHECK(f[7].get<Cap>()->length_mm == 102);         // NPS 8 cap E
  CHECK(f[2].dims.size() == 2);  // R and the table's B, with R tan 22.5° beside it
  CHECK(f[0].dims[0].status == "agree");
}

TEST_CASE("A disputed table row becomes a warning", "[network]") {
  Network net = ParseNetwork(NetworkJson(R"([{"type": "elbow", "angle_deg": 180, "toward": "+x"}])",
                                         R"({"nps": "10", "schedule": "40"})"));
  CHECK(net.warnings.empty());  // return O for NPS 10 agrees; K (not used) is disputed
  Network n34 = ParseNetwork(NetworkJson(R"([{"type": "elbow", "angle_deg": 90, "toward": "+x"}])",
                                         R"({"nps": "3/4", "schedule": "40"})"));
  REQUIRE(n34.warnings.size() == 1);
  CHECK_THAT(n34.warnings[0].message, Catch::Contains("disputed") && Catch::Contains("conflict"));
}
