#include "standards/standards.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace pipeclimb::standards;

TEST_CASE("B36.10M look-ups by NPS and schedule", "[standards]") {
  PipeSize p10 = LookupPipe("10", "40");
  CHECK(p10.id_mm == Approx(254.5).margin(0.05));
  CHECK(p10.od_mm == Approx(273.05).margin(1e-9));  // 10.75 in
  CHECK(p10.standard == "B36.10M");
  CHECK(LookupPipe("12", "40").id_mm == Approx(323.85 - 2 * 10.312).margin(1e-6));
  CHECK(LookupPipe("10", "std").wall_mm == Approx(LookupPipe("10", "40").wall_mm));
  CHECK(LookupPipe("10", "40S").standard == "B36.19M");
  CHECK(LookupPipe("1-1/4", "80").od_mm == Approx(42.164).margin(1e-3));
}

TEST_CASE("A size the tables lack names its neighbours and the explicit forms", "[standards]") {
  try {
    LookupPipe("11", "40");
    FAIL("NPS 11 was accepted");
  } catch (const StandardsError& e) {
    std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("NPS 11"));
    CHECK_THAT(m, Catch::Contains("10, 12"));
    CHECK_THAT(m, Catch::Contains("od_mm"));
    CHECK_THAT(m, Catch::Contains("id_mm"));
  }
  CHECK_THROWS_WITH(LookupPipe("10", "41"), Catch::Contains("listed: ") && Catch::Contains("40"));
  CHECK_THROWS_AS(NominalInches("ten"), StandardsError);
  CHECK_THROWS_AS(NominalInches("1-1"), StandardsError);
  CHECK(NominalInches("1-1/4") == 1.25);
  CHECK(NominalInches("3/4") == 0.75);
}

TEST_CASE("B16.9 fitting dimensions and their table status", "[standards]") {
  FittingDim a12 = LookupFitting("12", "elbow90_lr", "A");
  CHECK(a12.mm == 457);
  CHECK(a12.status == Status::kAgree);
  // A disputed row is reported as such.
  FittingDim a34 = LookupFitting("3/4", "elbow90_lr", "A");
  CHECK(a34.status == Status::kConflict);
  CHECK_THAT(a34.note, Catch::Contains("disputed"));
  CHECK(LookupFitting("10", "return180_lr", "K").status == Status::kConflict);
  CHECK_FALSE(FindFitting("30", "return180_lr", "O").has_value());
  CHECK_THROWS_WITH(LookupFitting("30", "return180_lr", "O"), Catch::Contains("1/2 to 24"));
}

TEST_CASE("The tables follow B16.9's own rules where the rules hold", "[standards]") {
  // LR 90° A = 1.5 NPS and SR A = 1.0 NPS (inches) for NPS 1..24; returns O = 2 A.
  for (const std::string& nps : PipeNpsList()) {
    double in = NominalInches(nps);
    if (in < 1 || in > 24) continue;
    if (nps == "3/4") continue;
    if (auto a = FindFitting(nps, "elbow90_lr", "A"))
      CHECK(a->mm == Approx(1.5 * in * 25.4).margin(1.0));
    if (auto a = FindFitting(nps, "elbow90_sr", "A")) CHECK(a->mm == Approx(in * 25.4).margin(1.0));
    auto a = FindFitting(nps, "elbow90_lr", "A");
    auto o = FindFitting(nps, "return180_lr", "O");
    if (a && o) CHECK(o->mm == Approx(2 * a->mm).margin(2.0));
  }
}

TEST_CASE("Every pipe row has a bore", "[standards]") {
  for (const std::string& nps : PipeNpsList())
    for (const std::string& s : SchedulesFor(nps)) {
      PipeSize p = LookupPipe(nps, s);
      CHECK(p.od_mm > 0);
      CHECK(p.id_mm > 0);
      CHECK(p.id_mm < p.od_mm);
    }
  CHECK_THAT(std::string(SourcesText()), Catch::Contains("NPS 11"));
}
