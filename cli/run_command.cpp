// calibrate run [CAMPAIGN] [-o DIR]: every fit of a campaign, with progress, into DIR.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <memory>
#include <vector>

#include "commands.h"
#include "contactcal/fit/campaign.h"

#ifndef CONTACTCAL_DEFAULT_CAMPAIGN
#define CONTACTCAL_DEFAULT_CAMPAIGN "data/sets/campaign.json"
#endif

namespace contactcal::cli {

namespace {
volatile std::sig_atomic_t run_stop_requested = 0;
extern "C" void request_run_stop(int signal_number) { run_stop_requested = signal_number; }
}  // namespace

void add_run_command(CLI::App& app, Action& action) {
  auto campaign_path = std::make_shared<std::string>(CONTACTCAL_DEFAULT_CAMPAIGN);
  auto output = std::make_shared<std::string>("results");
  CLI::App* run = app.add_subcommand("run", "run a campaign: every fit, parameters, plots, report");
  run->add_option("campaign", *campaign_path, "campaign JSON (default: the bundled data/sets/campaign.json)")
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", *output, "output directory (default: results/)");
  run->callback([campaign_path, output, &action]() {
    action = [campaign_path, output]() {
      const auto start = std::chrono::steady_clock::now();
      const Campaign campaign = read_campaign(*campaign_path);
      // Ctrl-C or SIGTERM: stop between fits, remove the staging directory, keep the previous
      // results, exit 128 + signal.
      run_stop_requested = 0;
      std::signal(SIGINT, request_run_stop);
      std::signal(SIGTERM, request_run_stop);
      CampaignSummary summary;
      try {
        summary = run_campaign(
            campaign, *output,
            [&](const std::string& line) {
              const double t =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              std::cerr << "calibrate run: " << std::fixed << std::setprecision(1) << t << " s  "
                        << line << std::defaultfloat << "\n";
            },
            &run_stop_requested);
      } catch (const CampaignInterrupted& e) {
        std::cerr << "calibrate run: " << e.what() << "\n";
        return 128 + static_cast<int>(run_stop_requested);
      }
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      for (const auto& w : summary.warnings) std::cerr << "calibrate: warning: " << w << "\n";
      // What this campaign wrote, top level first as a listing shows it (curves/, plots/ once).
      std::vector<std::string> listed;
      for (const std::string& file : summary.written) {
        const auto slash = file.find('/');
        const std::string top = slash == std::string::npos ? file : file.substr(0, slash + 1);
        if (std::find(listed.begin(), listed.end(), top) == listed.end()) listed.push_back(top);
      }
      std::cout << "wrote " << summary.written.size() << " files to " << *output << "/ ("
                << summary.fits.size() << (summary.fits.size() == 1 ? " fit):" : " fits):");
      for (std::size_t k = 0; k < listed.size(); ++k)
        std::cout << (k == 0 ? " " : ", ") << listed[k];
      std::cout << "\n";
      if (!summary.failures.empty()) {
        std::cerr << "calibrate: failed: " << summary.failures.size()
                  << " fit(s) did not converge:";
        for (const auto& f : summary.failures) std::cerr << " " << f;
        std::cerr << " (see report.md)\n";
        return 1;
      }
      return 0;
    };
  });
}

}  // namespace contactcal::cli
