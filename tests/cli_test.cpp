// End-to-end: the `calibrate` executable, its output files and its exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct CommandResult {
  int code;
  std::string output;  // stdout and stderr
};

CommandResult run_shell(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

CommandResult calibrate(const std::string& arguments) {
  return run_shell(std::string(CONTACTCAL_CALIBRATE) + " " + arguments + " 2>&1");
}

// The number a shell command prints last (scripts that end with `echo $?`).
int printed_exit_code(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  char code[16] = {0};
  const bool read = fgets(code, sizeof code, pipe) != nullptr;
  pclose(pipe);
  return read ? std::atoi(code) : -1;
}

// `script` run by sh (for limits and signal dispositions set before exec), stderr included.
CommandResult calibrate_in_shell(const std::string& script) {
  return run_shell("sh -c '" + script + "' 2>&1");
}

// A scratch directory of this test process: ctest runs tests in parallel processes.
std::string scratch_dir() {
  const std::string dir = ::testing::TempDir() + "/contactcal_cli_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

const std::string kParams =
    std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/glass_sphere_on_si_hertz.json";

TEST(Cli, SimulateImpactWritesACsvWithUnitsAndPrintsResults) {
  const std::string out = scratch_dir() + "/impact.csv";
  std::remove(out.c_str());
  const CommandResult run = calibrate("simulate impact --params " + kParams + " -o " + out);
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("normal_restitution"), std::string::npos);
  std::ifstream in(out);
  std::string line, header;
  while (std::getline(in, line))
    if (line.rfind("#", 0) != 0) {
      header = line;
      break;
    }
  EXPECT_EQ(header,
            "time[s],overlap[m],normal_force[N],tangential_force[N],velocity_x[m/s],velocity_z[m/"
            "s],spin_y[rad/s],plastic_overlap[m]");
}

// An input is never overwritten: -o naming a parameter file, however spelled (another path to
// it, a link to it), is refused before anything is written, and the file keeps its bytes.
TEST(Cli, SimulateAndExportRefuseToWriteOverTheirInputs) {
  const std::string dir = scratch_dir();
  const std::string params = dir + "/own_params.json", link = dir + "/link_to_params.json";
  std::filesystem::copy_file(kParams, params, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove(link);
  std::filesystem::create_symlink(params, link);
  const auto bytes = [&] {
    std::ifstream in(params, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const std::string before = bytes();
  const CommandResult rolling = calibrate("simulate rolling --params " + kParams + " --indenter " +
                                          params + " -o " + dir + "/./own_params.json");
  EXPECT_EQ(rolling.code, 2) << rolling.output;
  EXPECT_EQ(rolling.output, "calibrate: error: -o " + dir +
                                "/./own_params.json is the input "
                                "--indenter " +
                                params +
                                ": choose another output file (an input is never overwritten)\n");
  const CommandResult exported = calibrate("export --params " + params + " --to lammps -o " + link);
  EXPECT_EQ(exported.code, 2) << exported.output;
  EXPECT_EQ(bytes(), before);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
}

TEST(Cli, BadInputExitsTwoWithOneMessage) {
  CommandResult run = calibrate("simulate impact --params " + kParams + " --set normal.restitution=2");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.output,
            "calibrate: error: " + kParams +
                " with --set normal.restitution=2: normal.hertz.restitution = 2 is out of range: "
                "expected (0, 1]\n");
  run = calibrate("simulate impact --params " + kParams + " --set protocol.normal_speed=-1");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.output,
            "calibrate: error: --set: protocol.impact.normal_speed = -1 m/s is out of range: "
            "expected > 0\n");
  run = calibrate("simulate impact --params /nonexistent.json");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.output.find("--params: File does not exist: /nonexistent.json"), std::string::npos)
      << run.output;
  run = calibrate("simulate nonsense");
  EXPECT_EQ(run.code, 2);
}

const std::string kRolling =
    std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/glass_sphere_on_si_rolling.json";
const std::string kSinter =
    std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/polystyrene_sinter.json";

std::string csv_header(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("#", 0) != 0) return line;
  return "";
}

TEST(Cli, EveryProtocolWritesACsvWithUnitsInItsHeader) {
  const std::pair<std::string, std::string> runs[] = {
      {"indent", "time[s],displacement[m],normal_load[N],plastic_overlap[m]"},
      {"pull_off", "time[s],separation[m],normal_force[N],plastic_overlap[m]"},
      {"friction_loop", "time[s],displacement[m],lateral_force[N],normal_load[N],pass[1]"},
      {"rolling",
       "time[s],displacement[m],lateral_force[N],sliding_share[N],rolling_share[N],"
       "torsion_share[N],particle_x[m],particle_spin_y[rad/s]"},
      {"rail",
       "time[s],displacement[m],lateral_force[N],sliding_share[N],rolling_share[N],"
       "torsion_share[N],particle_x[m],particle_spin_y[rad/s]"},
      {"sinter", "time[s],temperature[K],overlap[m],plastic_overlap[m],neck_radius[m]"}};
  for (const auto& [protocol, header] : runs) {
    const std::string out = scratch_dir() + "/" + protocol + ".csv";
    std::remove(out.c_str());
    const std::string params = protocol == "sinter" ? kSinter : kRolling;
    const CommandResult run = calibrate("simulate " + protocol + " --params " + params + " -o " + out);
    ASSERT_EQ(run.code, 0) << protocol << ": " << run.output;
    EXPECT_EQ(csv_header(out), header) << protocol;
  }
}

TEST(Cli, ProtocolSettingsTakeUnitsAndBadOnesExitTwoNamingThem) {
  // A unit on a setting converts to SI: 45deg is the rail angle pi/4.
  CommandResult run = calibrate("simulate rail --params " + kRolling +
                                " --set protocol.rail_angle=45deg --set protocol.steps=100");
  EXPECT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("rail_angle                  0.785398 rad"), std::string::npos)
      << run.output;
  const std::pair<std::string, std::string> bad[] = {
      {"indent --set protocol.max_load=-1uN",
       "calibrate: error: --set: protocol.indent.max_load = -1e-06 N is out of range: expected > 0\n"},
      {"friction_loop --set protocol.speed=0",
       "calibrate: error: --set: protocol.friction_loop.speed = 0 m/s is out of range: expected > 0\n"},
      {"rail --set protocol.rail_angle=90deg",
       "calibrate: error: --set: protocol.rail.rail_angle = 1.5708 rad is out of range: "
       "expected [0, 1.5708)\n"},
      {"rail --set protocol.rail_angle=45N",
       "calibrate: error: --set protocol.rail_angle=45N: unit \"N\" (kg m s^-2) does not match the "
       "expected \"rad\" (rad)\n"},
      {"impact --set protocol.steps_per_collision=1.5",
       "calibrate: error: --set: protocol.impact.steps_per_collision = 1.5 is out of range: "
       "expected >= 2\n"},
  };
  for (const auto& [arguments, message] : bad) {
    run = calibrate("simulate " + arguments.substr(0, arguments.find(' ')) + " --params " + kRolling +
                    arguments.substr(arguments.find(' ')));
    EXPECT_EQ(run.code, 2) << arguments;
    EXPECT_EQ(run.output, message) << arguments;
  }
  run = calibrate("simulate sinter --params " + kSinter + " --set protocol.time_step=10s");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.output,
            "calibrate: error: protocol.time_step = 10 s is above the stability bound 5.55 s of the "
            "explicit sinter update (1/20 of the time to the plateau, tau delta_*/r_bar, at the hold "
            "temperature); set protocol.time_step to at most 5.55 s\n");
}

TEST(Cli, RunWritesEveryResultFileAndReplacesThePreviousResultsOnlyAtTheEnd) {
  const std::string out = scratch_dir() + "/contactcal_results";
  const std::string campaign = std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/campaign.json";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out + "/plots");
  // The run replaces the whole folder: one holding a file no run writes is refused untouched.
  { std::ofstream(out + "/notes.txt") << "the user's"; }
  const CommandResult refused = calibrate("run " + campaign + " -o " + out);
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_EQ(refused.output, "calibrate: error: " + out +
                                ": holds notes.txt, which calibrate run does not write; a run "
                                "replaces the whole folder, so it would be lost: move it "
                                "elsewhere or choose another -o\n");
  EXPECT_TRUE(std::filesystem::exists(out + "/notes.txt"));
  std::filesystem::remove(out + "/notes.txt");
  // An earlier run's results are replaced, old plots and all.
  { std::ofstream(out + "/fits.csv") << "from an earlier run"; }
  { std::ofstream(out + "/plots/gone.svg") << "from an earlier run"; }
  const CommandResult run = calibrate("run " + campaign + " -o " + out);
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("[20/20] neck_replay (sinter_replay)"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/plots/gone.svg"));
  for (const char* file : {"parameters.json", "fits.csv", "report.md", "report.html",
                           "curves/sliding_untreated.csv", "plots/sliding_untreated.png",
                           "plots/sliding_untreated.svg", "plots/neck_replay.svg"}) {
    ASSERT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
    EXPECT_GT(std::filesystem::file_size(out + "/" + file), 100u) << file;
  }
  std::ifstream html(out + "/report.html");
  std::stringstream text;
  text << html.rdbuf();
  EXPECT_NE(text.str().find("<img src=\"plots/rolling_untreated_lambda_a.svg\""), std::string::npos);
  // report.md gives each fit's parameters with the digits their standard errors allow and their
  // 95% intervals (t with 87 degrees of freedom), and names the strongly correlated pair. The
  // synthetic indentation curve was drawn from k1 = 1e4 N/m, k_max = 5e4 N/m, delta_max = 100 nm
  // with noise: the fit recovers each within half a standard error, and k_max and delta_max, which
  // the unloading branches share, are correlated at 0.96.
  std::ifstream md_file(out + "/report.md");
  std::stringstream md;
  md << md_file.rdbuf();
  for (const char* row : {"| k1 | 9999.9 &plusmn; 1.9 N/m | 9996.1 .. 10003.7 N/m |",
                          "| k_max | 50014 &plusmn; 32 N/m | 49952 .. 50077 N/m |",
                          "| delta_max | 100.011 &plusmn; 0.026 nm | 99.960 .. 100.062 nm |",
                          "k_max and delta_max are correlated at 0.959"})
    EXPECT_NE(md.str().find(row), std::string::npos) << row;
  // fits.csv: each parameter in SI with its unit, and each fit's rmse with the unit of the
  // quantity fitted (the neck radius in m, the lateral force in N).
  std::ifstream fits_file(out + "/fits.csv");
  std::string fits_line;
  std::getline(fits_file, fits_line);  // the comment
  std::getline(fits_file, fits_line);
  EXPECT_EQ(fits_line,
            "fit,model,parameter,value,stderr,ci95_low,ci95_high,unit,n_points,rmse,aic,"
            "bic,converged,rmse_unit");
  std::map<std::string, std::string> rmse_unit;
  while (std::getline(fits_file, fits_line))
    rmse_unit[fits_line.substr(0, fits_line.find(','))] =
        fits_line.substr(fits_line.rfind(',') + 1);
  EXPECT_EQ(rmse_unit["neck_frenkel"], "m");
  EXPECT_EQ(rmse_unit["sliding_untreated"], "N");
  EXPECT_EQ(rmse_unit["rolling_roughness"], "1");
  // The curve files name the data by file name, not by the path it was read from on this
  // machine: each rail angle's points, then its line.
  std::ifstream rail_curves(out + "/curves/rail.csv");
  std::string line;
  std::getline(rail_curves, line);  // the title
  std::getline(rail_curves, line);  // the header
  std::getline(rail_curves, line);
  EXPECT_EQ(line.substr(0, line.find(",data,")), "\"rail.csv, 25 deg\"");
  // parameters.json is a complete parameter file: `simulate` accepts it.
  const CommandResult replay = calibrate("simulate friction_loop --params " + out + "/parameters.json");
  EXPECT_EQ(replay.code, 0) << replay.output;
  // bed_parameters.json: the polystyrene contact with the fitted sinter law, which the bed reads.
  const CommandResult bed = calibrate("bed --params " + out + "/bed_parameters.json --particles 100 "
                                      "--stage deposit --set bed.deposit_time_limit=0.2s -o " +
                                      out + "/bed");
  EXPECT_EQ(bed.code, 0) << bed.output;
  EXPECT_TRUE(std::filesystem::exists(out + "/bed/timeseries.csv")) << bed.output;
}

// Every file under `dir` with its bytes.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    files[std::filesystem::relative(entry.path(), dir).string()] = bytes.str();
  }
  return files;
}

// Issue 7: a run interrupted half-way (SIGINT once the tenth of 20 fits has started; the plots
// take the next ~2 s) and a run that hits a full disk (a 4 KB file-size limit with SIGXFSZ
// ignored, so writes fail with EFBIG as on a full disk) leave the earlier results byte for byte,
// and no staging directory behind.
TEST(Cli, InterruptedOrFullDiskRunLeavesThePreviousResultsByteForByte) {
  const std::string out = scratch_dir() + "/contactcal_kept";
  std::filesystem::remove_all(out);
  const std::string campaign = std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/campaign.json";
  ASSERT_EQ(calibrate("run " + campaign + " -o " + out).code, 0);
  const auto before = snapshot(out);
  ASSERT_GT(before.size(), 40u);
  const std::string log = scratch_dir() + "/contactcal_kept.log";
  const std::string interrupted =
      "sh -c '" + std::string(CONTACTCAL_CALIBRATE) + " run " + campaign + " -o " + out +
      " >/dev/null 2>" + log + " & pid=$!; until grep -q \"\\[10/20\\]\" " + log +
      "; do sleep 0.01; done; kill -INT $pid; wait $pid; echo $?'";
  EXPECT_EQ(printed_exit_code(interrupted), 130);
  std::ifstream log_file(log);
  std::stringstream log_text;
  log_text << log_file.rdbuf();
  EXPECT_NE(log_text.str().find("interrupted: " + out + " keeps the previous results unchanged"),
            std::string::npos) << log_text.str();
  EXPECT_TRUE(snapshot(out) == before) << "the interrupted run changed " << out;
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
  EXPECT_FALSE(std::filesystem::exists(out + ".previous"));

  const CommandResult full = calibrate_in_shell("trap \"\" XFSZ; ulimit -f 8; exec " +
                                                std::string(CONTACTCAL_CALIBRATE) + " run " +
                                                campaign + " -o " + out);
  EXPECT_EQ(full.code, 1) << full.output;
  EXPECT_NE(full.output.find("File too large; the previous file is kept (a full disk?); " + out +
                             " keeps the previous results unchanged"),
            std::string::npos)
      << full.output;
  EXPECT_TRUE(snapshot(out) == before) << "the run on a full disk changed " << out;
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

TEST(Cli, ReadOnlyOutputPlaceFailsBeforeAnythingIsWritten) {
  // Issue 7: a results directory whose folder cannot be written. Root writes anywhere, so as root
  // the run is made as user nobody (setpriv); otherwise the folder is made read-only.
  const std::string parent = scratch_dir() + "/contactcal_readonly";
  std::filesystem::remove_all(parent);
  std::filesystem::create_directories(parent + "/results");
  { std::ofstream(parent + "/results/fits.csv") << "from an earlier run"; }
  std::string prefix;
  if (::geteuid() == 0) {
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    if (run_shell(prefix + std::string(CONTACTCAL_CALIBRATE) + " --version >/dev/null 2>&1").code != 0)
      GTEST_SKIP() << "cannot run calibrate as user nobody here (setpriv, or the build is not "
                      "readable by others)";
  } else {
    std::filesystem::permissions(parent, std::filesystem::perms::owner_read |
                                             std::filesystem::perms::owner_exec);
  }
  const CommandResult run = run_shell(prefix + std::string(CONTACTCAL_CALIBRATE) + " run " +
                                      std::string(CONTACTCAL_SOURCE_DIR) +
                                      "/data/sets/campaign.json -o " + parent + "/results 2>&1");
  std::filesystem::permissions(parent, std::filesystem::perms::owner_all);
  EXPECT_EQ(run.code, 1) << run.output;
  EXPECT_EQ(run.output, "calibrate: failed: cannot write the results beside " + parent +
                            "/results (in " + parent + "/results.partial: Permission denied); " +
                            parent + "/results keeps the previous results unchanged\n");
  EXPECT_TRUE(std::filesystem::exists(parent + "/results/fits.csv"));
  EXPECT_FALSE(std::filesystem::exists(parent + "/results.partial"));
  std::filesystem::remove_all(parent);
}

TEST(Cli, BedStopsOnSigtermWithARestartFileAndContinuesFromIt) {
  const std::string out = scratch_dir() + "/bed";
  std::filesystem::remove_all(out);
  const CommandResult bad = calibrate("bed --stage deposit,bake -o " + out);
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("unknown stage 'bake'"), std::string::npos) << bad.output;
  // SIGTERM half a second in: exit 128 + 15, the outputs so far and a restart file are written.
  // The run must outlast the half second: with a 4 s deposit it took 0.55 s on session 19's VM
  // and once ended before the signal (exit 0); a 16 s deposit takes about 2.2 s.
  const std::string command = "sh -c '" + std::string(CONTACTCAL_CALIBRATE) +
                              " bed --particles 100 --stage deposit --set bed.threads=1 "
                              "--set bed.settle_speed=1e-15 --set bed.deposit_time_limit=16s -o " + out +
                              " >/dev/null 2>&1 & pid=$!; sleep 0.5; kill -TERM $pid; wait $pid; "
                              "echo $?'";
  EXPECT_EQ(printed_exit_code(command), 143);
  ASSERT_TRUE(std::filesystem::exists(out + "/timeseries.csv"));
  std::string restart;
  for (const auto& entry : std::filesystem::directory_iterator(out))
    if (entry.path().filename().string().rfind("restart_", 0) == 0) restart = entry.path().string();
  ASSERT_FALSE(restart.empty());
  const CommandResult continued = calibrate("bed --restart " + restart + " -o " + out);
  EXPECT_EQ(continued.code, 0) << continued.output;
  EXPECT_TRUE(std::filesystem::exists(restart)) << "the input restart file was replaced";
}

TEST(Cli, FitPrintsJsonAndBadDataExitsTwo) {
  const std::string sets = std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/";
  CommandResult run = calibrate("fit coulomb " + sets + "sliding_untreated.csv --json");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("\"model\": \"coulomb\""), std::string::npos);
  EXPECT_NE(run.output.find("\"converged\": true"), std::string::npos);
  EXPECT_NE(run.output.find("\"n_points\": 200"), std::string::npos);
  // The table's 95% intervals in the digits of their standard errors: k1 of the synthetic
  // indentation curve, 9999.94 +- 1.91 N/m with t = 1.99 (87 degrees of freedom), and delta_max
  // in SI metres, 100.011 +- 0.026 nm.
  run = calibrate("fit indent " + sets + "indent_plastic_synthetic.csv");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("9996.1 .. 10003.7  N/m"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("(0.99960 .. 1.00062)e-7  m"), std::string::npos) << run.output;
  const std::string bad = scratch_dir() + "/bad.csv";
  { std::ofstream(bad) << "normal_load[uN],lateral_force[uN]\n1,2\n2,oops\n3,4\n"; }
  run = calibrate("fit coulomb " + bad);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.output, "calibrate: error: " + bad + ":3:2: lateral_force: expected a finite number, found \"oops\"\n");
}

TEST(Cli, BundledDatasetsAreWhatTheGeneratorWrites) {
  // Provenance: data/sets/*.csv must be reproducible from tools/generate_datasets.cpp.
  const std::string out = scratch_dir() + "/contactcal_sets";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out + "/params");
  const std::string sets = std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets";
  for (const char* p :
       {"glass_sphere_on_si_hertz.json", "polystyrene_sinter.json", "colloid_probe_plastic.json"})
    std::filesystem::copy_file(sets + "/params/" + p, out + "/params/" + p);
  const std::string generator = std::filesystem::path(CONTACTCAL_CALIBRATE).parent_path().parent_path().string() +
                                "/tools/generate_datasets";
  ASSERT_EQ(std::system((generator + " " + out + " > /dev/null").c_str()), 0);
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    if (entry.path().extension() != ".csv") continue;
    std::ifstream a(entry.path()), b(sets + "/" + entry.path().filename().string());
    std::stringstream ta, tb;
    ta << a.rdbuf();
    tb << b.rdbuf();
    EXPECT_EQ(ta.str(), tb.str()) << entry.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, 12);
}

TEST(Cli, VersionAndHelp) {
  CommandResult run = calibrate("--version");
  EXPECT_EQ(run.code, 0);
  EXPECT_EQ(run.output.rfind("calibrate (contactcal) ", 0), 0u);
  run = calibrate("simulate impact --help");
  EXPECT_EQ(run.code, 0);
  EXPECT_NE(run.output.find("protocol.normal_speed [m/s] = 0.2"), std::string::npos);
}

TEST(Cli, DocsParameterTableIsTheModelsCommandOutput) {
  // docs/parameters.md must not drift from the code's parameter tables.
  const CommandResult run = calibrate("models --markdown");
  ASSERT_EQ(run.code, 0);
  std::ifstream in(std::string(CONTACTCAL_SOURCE_DIR) + "/docs/parameters.md");
  std::stringstream docs;
  docs << in.rdbuf();
  EXPECT_EQ(docs.str(), run.output) << "regenerate with: calibrate models --markdown -o docs/parameters.md";
}

}  // namespace

namespace {

// The layer thickness at the end of a bed time series [m] (column layer_thickness[m]).
double final_thickness(const std::string& csv) {
  std::ifstream in(csv);
  std::string line, last;
  int column = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (column < 0) {
      std::stringstream header(line);
      std::string name;
      for (int c = 0; std::getline(header, name, ','); ++c)
        if (name == "layer_thickness[m]") column = c;
      continue;
    }
    last = line;
  }
  std::stringstream row(last);
  std::string cell;
  for (int c = 0; std::getline(row, cell, ','); ++c)
    if (c == column) return std::stod(cell);
  return std::nan("");
}

}  // namespace

TEST(Cli, ExportedBedDeckDepositsLikeTheBedOnOneAndTwoMpiRanks) {
  if (std::system("command -v lmp > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "lmp (Debian package lammps) is not installed";
  const std::string dir = scratch_dir() + "/bed_deck";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // 200 particles of the chapter's bed, deposited for 8 s (settled: rms speed ~1e-8 m/s).
  const std::string settings = " --set bed.particles=200 --set bed.deposit_time_limit=8s";
  const CommandResult deck = calibrate("export --params " + std::string(CONTACTCAL_SOURCE_DIR) +
                                       "/data/sets/params/polystyrene_sinter.json --to lammps "
                                       "--deck bed" + settings + " -o " + dir + "/deck.in");
  ASSERT_EQ(deck.code, 0) << deck.output;
  const CommandResult ours = calibrate("bed --stage deposit" + settings +
                                       " --set bed.settle_speed=1e-15 --set bed.threads=1 -o " +
                                       dir + "/ours");
  ASSERT_EQ(ours.code, 0) << ours.output;
  const double thickness = final_thickness(dir + "/ours/timeseries.csv");
  ASSERT_GT(thickness, 0.0);

  auto run_lammps = [&](const std::string& launcher) {
    std::filesystem::remove(dir + "/bed_result.txt");
    const std::string command = "cd " + dir + " && " + launcher +
                                "lmp -in deck.in -log none -screen none > lammps.out 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream result(dir + "/bed_result.txt");
    double particles = 0.0, lammps_thickness = 0.0;
    result >> particles >> lammps_thickness;
    EXPECT_EQ(particles, 200.0) << launcher;
    // The issue: the settled layer within 5% of calibrate bed's (measured: 1.1%; the packings
    // differ in detail because the two codes' round-off differs from the first collision on).
    EXPECT_NEAR(lammps_thickness / thickness, 1.0, 0.05)
        << launcher << ": LAMMPS " << lammps_thickness << " m, contactcal " << thickness << " m";
  };
  run_lammps("");
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun (Debian package openmpi-bin) is not installed: 2-rank run skipped";
  run_lammps("mpirun --allow-run-as-root --oversubscribe -np 2 ");
}
