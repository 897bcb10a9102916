// pipeclimb-simulate/1: the summary of each drive (traverse time, energy, slip per track, climbing
// margin), and the time series as CSV.
#include <cmath>
#include <ostream>

#include "core/format.h"
#include "core/ids.h"
#include "core/table.h"
#include "records/records.h"

namespace pipeclimb::records {
namespace {
using format::Fixed;
using format::Round;

void SummaryJson(JsonWriter& w, const dynamics::SimSummary& s) {
  w.BeginObject();
  // The bends: track speeds over each bend's core, compressions and normal forces at its middle.
  w.Key("bends").BeginArray();
  for (const auto& b : s.bends) {
    w.BeginObject()
        .Field("angle_deg", Round(b.angle_deg, 3))
        .Field("core_from_mm", Round(b.s0_mm, 2))
        .Field("core_to_mm", Round(b.s1_mm, 2))
        .Field("covered", b.covered)
        .Field("index", b.fitting);
    w.Key("tracks").BeginArray();
    for (int i = 0; i < 3; ++i)
      w.BeginObject()
          .Field("compression_mm", Round(b.mid_compression_mm[i], 4))
          .Field("id", TrackName(i))
          .Field("normal_n", Round(b.mid_normal_n[i], 3))
          .Field("speed_mm_s", Round(b.mean_u_mm_s[i], 4))
          .EndObject();
    w.EndArray().EndObject();
  }
  w.EndArray();
  if (std::isfinite(s.climb_margin))
    w.Field("climb_margin", Round(s.climb_margin, 4));
  else
    w.Key("climb_margin").Null();
  w.Field("completed", s.completed).Field("distance_mm", Round(s.distance_mm, 3));
  w.Key("energy")
      .BeginObject()
      .Field("balance_error", Round(s.energy.BalanceError(), 6))
      .Field("contact_J", Round(s.energy.contact_j, 5))
      .Field("damping_J", Round(s.energy.damping_j, 5))
      .Field("gear_loss_J", Round(s.energy.gear_loss_j, 5))
      .Field("kinetic_J", Round(s.energy.kinetic_j, 6))
      .Field("motor_J", Round(s.energy.motor_j, 5))
      .Field("motor_driving_J", Round(s.energy.motor_driving_j, 5))
      .Field("motor_fed_back_J", Round(s.energy.motor_fed_back_j, 5))
      .Field("output_J", Round(s.energy.output_j, 5))
      .Field("potential_J", Round(s.energy.potential_j, 5))
      .Field("rolling_J", Round(s.energy.rolling_j, 5))
      .Field("slip_J", Round(s.energy.slip_j, 5))
      .Field("spring_J", Round(s.energy.spring_j, 5))
      .EndObject();
  w.Field("kinematic_time_s", Round(s.kinematic_time_s, 4)).Field("lost_mm", Round(s.lost_mm, 4));
  w.Field("solver_fallbacks", s.solver_fallbacks).Field("stalled", s.stalled);
  w.Field("steps", s.steps);
  w.Key("stopped_by");
  if (s.stopped)
    w.BeginObject().Field("check", s.stop_reason).Field("s_mm", Round(s.stop_s_mm, 2)).EndObject();
  else
    w.Null();
  w.Key("tracks").BeginArray();
  for (int i = 0; i < 3; ++i)
    w.BeginObject()
        .Field("id", TrackName(i))
        .Field("max_slip_mm_s", Round(s.max_slip_mm_s[i], 5))
        .Field("rms_slip_mm_s", Round(s.rms_slip_mm_s[i], 5))
        .EndObject();
  w.EndArray();
  // No traverse time for a robot that does not get through.
  w.Key("traverse_time_s");
  if (s.completed)
    w.Value(Round(s.traverse_time_s, 4));
  else
    w.Null();
  w.EndObject();
}
}  // namespace

void WriteSimulateJson(JsonWriter& w, const SimulateRun& s) {
  const network::Network& net = s.route->network();
  w.BeginObject();
  if (s.compare_engines) {
    w.Field("drive", dynamics::ToString(s.runs.front().layout));
    w.Field("dt_ms", s.dt_ms);
    w.Key("engines").BeginArray();
    for (const auto& r : s.runs) {
      w.BeginObject().Field("engine", r.engine);
      if (r.engine == "multibody") w.Field("engine_name", s.multibody_engine);
      w.Key("summary");
      SummaryJson(w, r.result->summary);
      w.EndObject();
    }
    w.EndArray();
    w.Field("file", net.file).Field("format", "pipeclimb-simulate/2");
    w.Field("mu_deg", s.mu_deg).Field("name", net.name);
    w.EndObject();
    return;
  }
  if (s.compare) {
    w.Key("drives").BeginArray();
    for (const auto& r : s.runs) {
      w.BeginObject().Field("drive", dynamics::ToString(r.layout)).Key("summary");
      SummaryJson(w, r.result->summary);
      w.EndObject();
    }
    w.EndArray();
  } else {
    w.Field("drive", dynamics::ToString(s.runs.front().layout));
  }
  w.Field("dt_ms", s.dt_ms);
  if (!s.compare) {
    w.Field("engine", s.runs.front().engine);
    if (s.runs.front().engine == "multibody") w.Field("engine_name", s.multibody_engine);
  }
  w.Field("file", net.file).Field("format", "pipeclimb-simulate/2");
  w.Field("mu_deg", s.mu_deg).Field("name", net.name);
  if (!s.compare) {
    w.Key("summary");
    SummaryJson(w, s.runs.front().result->summary);
  }
  w.EndObject();
}

void WriteSimulateText(std::ostream& os, const SimulateRun& s) {
  const network::Network& net = s.route->network();
  os << net.name << "  (" << net.file << "), mu = " << Fixed(s.mu_deg, 1) << " deg, step "
     << Fixed(s.dt_ms, 2) << " ms";
  if (!s.multibody_engine.empty()) os << "; multibody: " << s.multibody_engine;
  os << "\n\n";
  std::vector<std::string> header = {"quantity"};
  for (const auto& r : s.runs)
    header.push_back(s.compare_engines ? r.engine
                                       : std::string(dynamics::ToString(r.layout)) +
                                             (r.engine == "reduced" ? "" : " (" + r.engine + ")"));
  TextTable t(header);
  auto row = [&](const std::string& name, auto get) {
    std::vector<std::string> cells = {name};
    for (const auto& r : s.runs) cells.push_back(get(r.result->summary));
    t.Add(cells);
  };
  row("traverse time s", [](const auto& x) {
    if (x.completed) return Fixed(x.traverse_time_s, 3);
    if (x.stopped)
      return x.distance_mm <= 0
                 ? "cannot enter (" + x.stop_reason + " fails)"
                 : "stops at s = " + Fixed(x.stop_s_mm, 1) + " mm (" + x.stop_reason + " fails)";
    return "stalled at s = " + Fixed(x.stop_s_mm, 1) + " mm";
  });
  row("kinematic time s", [](const auto& x) { return Fixed(x.kinematic_time_s, 3); });
  row("tracks ahead of body mm", [](const auto& x) { return Fixed(x.lost_mm, 2); });
  row("motor work J", [](const auto& x) { return Fixed(x.energy.motor_j, 3); });
  row("  driving / fed back J", [](const auto& x) {
    return Fixed(x.energy.motor_driving_j, 3) + " / " + Fixed(x.energy.motor_fed_back_j, 3);
  });
  row("gear loss J", [](const auto& x) { return Fixed(x.energy.gear_loss_j, 3); });
  row("output work J", [](const auto& x) { return Fixed(x.energy.output_j, 3); });
  row("potential J", [](const auto& x) { return Fixed(x.energy.potential_j, 3); });
  row("slip loss J", [](const auto& x) { return Fixed(x.energy.slip_j, 4); });
  row("rolling loss J", [](const auto& x) { return Fixed(x.energy.rolling_j, 3); });
  row("spring energy gained J", [](const auto& x) { return Fixed(x.energy.spring_j, 4); });
  row("balance error %", [](const auto& x) { return Fixed(100 * x.energy.BalanceError(), 4); });
  for (int i = 0; i < 3; ++i)
    row("rms / max slip " + TrackName(i) + " mm/s", [i](const auto& x) {
      return Fixed(x.rms_slip_mm_s[i], 3) + " / " + Fixed(x.max_slip_mm_s[i], 2);
    });
  row("linkage damping / contact J", [](const auto& x) {
    return Fixed(x.energy.damping_j, 3) + " / " + Fixed(x.energy.contact_j, 3);
  });
  // Bends: the mean track speeds over each bend's core, the compressions at its middle.
  if (!s.runs.empty())
    for (size_t b = 0; b < s.runs.front().result->summary.bends.size(); ++b) {
      const auto& bend = s.runs.front().result->summary.bends[b];
      const std::string name =
          "route[" + std::to_string(bend.fitting) + "] " + Fixed(bend.angle_deg, 0) + " deg bend";
      row(name + " speeds A/B/C mm/s", [b](const auto& x) {
        if (b >= x.bends.size() || !x.bends[b].covered) return std::string("-");
        const auto& u = x.bends[b].mean_u_mm_s;
        return Fixed(u[0], 2) + " / " + Fixed(u[1], 2) + " / " + Fixed(u[2], 2);
      });
      row(name + " mid compression mm", [b](const auto& x) {
        if (b >= x.bends.size() || !x.bends[b].covered) return std::string("-");
        const auto& c = x.bends[b].mid_compression_mm;
        return Fixed(c[0], 2) + " / " + Fixed(c[1], 2) + " / " + Fixed(c[2], 2);
      });
    }
  row("climb margin x",
      [](const auto& x) { return std::isfinite(x.climb_margin) ? Fixed(x.climb_margin, 3) : "-"; });
  t.Print(os);
}

void WriteSeriesCsv(std::ostream& os, const dynamics::SimResult& r) {
  os.precision(8);
  os << "t_s,s_mm,v_mm_s";
  for (char id : {'A', 'B', 'C'})
    os << ",u_" << id << "_mm_s,g_" << id << "_mm_s,slip_" << id << "_mm_s,F_" << id << "_n,N_"
       << id << "_n";
  os << ",motor_torque_nm,motor_power_w,motor_rpm,spring_force_n\n";
  for (const auto& s : r.series) {
    os << s.t_s << "," << s.s_mm << "," << s.v_mm_s;
    for (int i = 0; i < 3; ++i)
      os << "," << s.u_mm_s[i] << "," << s.g_mm_s[i] << "," << s.slip_mm_s[i] << "," << s.force_n[i]
         << "," << s.normal_n[i];
    os << "," << s.motor_torque_nm << "," << s.motor_power_w << "," << s.motor_rpm << ","
       << s.spring_force_n << "\n";
  }
}

}  // namespace pipeclimb::records
