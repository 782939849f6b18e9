// `settler bench lattice | coupled | contacts`: benchmarks that print figures.
#include <cstdio>
#include <memory>

#include "perf/contact_bench.hpp"
#include "perf/coupled_bench.hpp"
#include "perf/lattice_bench.hpp"
#include "queue_bench.hpp"
#include "verbs.hpp"

namespace settler::cli {

void add_bench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks that print figures");
  bench->require_subcommand(1);
  auto* lat = bench->add_subcommand(
      "lattice",
      "Speed of the fused stream-collide sweep (MLUPS) on a periodic cube, with the memory "
      "bandwidth measured in the same run on the same arrays and the fraction of it reached");
  auto o = std::make_shared<perf::LatticeBenchOptions>();
  auto collision = std::make_shared<std::string>("mrt");
  auto precision = std::make_shared<std::string>("double");
  auto json = std::make_shared<bool>(false);
  lat->add_option("--size", o->size, "Edge of the cube in cells")->capture_default_str();
  lat->add_option("--collision", *collision, "Collision operator")
      ->check(CLI::IsMember(enum_names(lattice::CollisionKind{}).names()))
      ->capture_default_str();
  lat->add_option("--precision", *precision, "Storage and arithmetic precision")
      ->check(CLI::IsMember(enum_names(lattice::Precision{}).names()))
      ->capture_default_str();
  lat->add_option("--threads", o->threads, "OpenMP threads (default: all cores)");
  lat->add_option("--repeat", o->repeats, "Alternating kernel/ceiling rounds (medians)")
      ->capture_default_str();
  lat->add_option("--seconds", o->seconds, "Duration of each timed round")->capture_default_str();
  lat->add_flag("--json", *json, "Print the report as JSON");
  lat->callback([o, collision, precision, json] {
    o->collision = enum_from_name<lattice::CollisionKind>(*collision, "--collision");
    o->precision = enum_from_name<lattice::Precision>(*precision, "--precision");
    const auto report = perf::run_lattice_bench(*o);
    std::fputs((*json ? report.to_json() + "\n" : report.to_text()).c_str(), stdout);
  });

  auto* cpl = bench->add_subcommand(
      "coupled",
      "Cost of two moving AR 0.1 disks on the paper's set-up: fluid-only steps against full "
      "coupled steps on the same lattice, with the seconds of every effect");
  auto c = std::make_shared<perf::CoupledBenchOptions>();
  auto cprec = std::make_shared<std::string>("double");
  auto cjson = std::make_shared<bool>(false);
  cpl->add_option("--deq", c->deq, "Equivalent diameter in cells")->capture_default_str();
  cpl->add_option("--precision", *cprec, "Storage precision")
      ->check(CLI::IsMember(enum_names(lattice::Precision{}).names()))
      ->capture_default_str();
  cpl->add_option("--threads", c->threads, "OpenMP threads (default: all cores)");
  cpl->add_option("--repeat", c->repeats, "Alternating rounds (medians)")->capture_default_str();
  cpl->add_option("--steps", c->steps, "Steps per round")->capture_default_str();
  cpl->add_flag("--json", *cjson, "Print the report as JSON");
  cpl->callback([c, cprec, cjson] {
    c->precision = enum_from_name<lattice::Precision>(*cprec, "--precision");
    const auto report = perf::run_coupled_bench(*c);
    std::fputs((*cjson ? report.to_json() + "\n" : report.to_text()).c_str(), stdout);
  });

  auto* con = bench->add_subcommand(
      "contacts", "Microseconds of the narrow phase (full and tracked) and of a contact step");
  auto co = std::make_shared<perf::ContactBenchOptions>();
  auto cojson = std::make_shared<bool>(false);
  con->add_option("--calls", co->calls, "Narrow-phase calls per variant")->capture_default_str();
  con->add_option("--steps", co->steps, "Contact-model steps")->capture_default_str();
  con->add_flag("--json", *cojson, "Print the report as JSON");
  con->callback([co, cojson] {
    const auto report = perf::run_contact_bench(*co);
    std::fputs((*cojson ? report.to_json() + "\n" : report.to_text()).c_str(), stdout);
  });

  auto* que = bench->add_subcommand(
      "queue", "Jobs per second of the queue: submit, claim and complete N jobs (no simulation)");
  auto qo = std::make_shared<orchestrator::QueueBenchOptions>();
  auto qjson = std::make_shared<bool>(false);
  que->add_option("--jobs", qo->jobs, "Jobs in the sweep")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  que->add_flag("--json", *qjson, "Print the report as JSON");
  que->callback([qo, qjson] {
    const auto report = orchestrator::run_queue_bench(*qo);
    std::fputs((*qjson ? report.to_json() + "\n" : report.to_text()).c_str(), stdout);
  });
}

}  // namespace settler::cli
