// rotaryctl: the command-line client of rotaryd.
#include <iostream>

#include "tools/rotaryctl/cli.hpp"

namespace {

constexpr const char* usage = R"(Usage: rotaryctl [global options] COMMAND [args]

Global options:
  --url URL          rotaryd address (default: $ROTARY_URL, else DATA_DIR/rotaryd.port, else http://127.0.0.1:8080)
  --data-dir DIR     find the port file and tokens.json of a local rotaryd here
  --token TOKEN      API token (default: $ROTARY_TOKEN, else --token-file)
  --token-file FILE  a file holding a token, or a tokens.json (then --role picks one)
  --role ROLE        which token of a tokens.json to use (default: the least the command needs)
  --json             print the server's JSON instead of tables

Commands:
  health                                  is rotaryd up; versions
  backup FILE                             (admin) a consistent copy of the database (restore: rotaryd --restore)
  check [--quick]                         (admin) check the database for damage (exit 1 if damaged)
  aircraft [list] | show ID | create FILE aircraft definitions (docs/DESIGN.md aircraft JSON)
  load AIRCRAFT.json [TABLE.csv...] [--config NAME]
                                          create the aircraft (or find it by name) and import the
                                          tables not imported yet
  import --aircraft ID [--config NAME] TABLE.csv...
                                          import coefficient tables (all or nothing per file)
  datasets [--aircraft ID]                list datasets
  export [dataset] --dataset ID [--format csv|json] [-o FILE]
                                          a dataset's points (coefficient-table CSV or JSON)
  export buildup --aircraft ID [--format csv|json] [--de X] [--da X] [--dr X]
                 [--configurations ID,ID] [-o FILE]
                                          component build-up: each configuration and what its
                                          components add (W = BW - B ...) at common conditions
  mass-case add --aircraft ID FILE | show ID | delete ID
  tokens [list] | create ROLE [--name N] | revoke ID
  configuration add --aircraft ID NAME [--components B,W,H,V] [--model FILE] | show ID
                                          a configuration (build-up state) with its model-scale geometry
  runs [list] [--state S] | show ID | points ID
  runs start --configuration ID [--kind wind_on|tare] [--de X] [--da X] [--dr X]
             --alpha LIST --beta LIST --rate LIST [--revolutions N] [--sample-rate HZ] [--velocity M_S]
             [--source simulated|external] [--rig ID] [--seed N] [--truth gtm-t2|trainer|dataset:ID]
             [--pace realtime|fast] [--file RUN.json] [--watch]
                                          queue a run; LIST is 0,10,20 or first:last:step
  runs watch ID                           a line per reduced point until the run ends (exit 0 if completed)
  runs abort ID | resume ID [--watch] | reduce ID
  predictions --dataset ID [--mass-case ID | --inline MASS_CASE.json]
                                          the predicted steady spins (live, or for a mass case given inline)
  simulate --aircraft ID (--mode DATASET [--direction right|left] | --trim V_M_S) [--altitude M]
           [--controls t:de:da:dr,...] [--recovery-at S] [--duration S] [--mass-case ID] [--stepper rk4|dopri5]
           [--aero-datasets ID,ID,... | --aero-configuration ID] [--oscillation-tables ID,ID,ID]
           [--outside-data continue|stop] [--ground M] [--wait] | simulate --file REQUEST.json [--wait]
                                          a 6-DOF simulation (on a predicted spin, or from a glide trim) on
                                          GTM's database, or on stored datasets (one per control setting)
                                          plus imported forced-oscillation tables; --wait prints its metrics
                                          and where it left the aerodynamic data
  oscillation import --aircraft ID [--name N] TABLE.csv | list --aircraft ID
                                          forced-oscillation tables (alpha_deg, p_hat|q_hat|r_hat, dC...)
  simulations [list] | show ID | cancel ID | history ID [--format csv|json] [-o FILE] | card ID CARD.json
                                          metrics, time history, a spin test card's checks (exit 1 if any fails)
  rigs [list] | show | calibrate RIG FILE  balance calibrations ({"interactions": 6×6, "second_order": 6×6})
  rigs register RIG [--secret-file F]     (admin) register a rig for the rig port; its secret, shown once,
                                          goes to F (mode 0600) or stdout
  rigs secret RIG [--secret-file F]       (admin) issue the rig a new secret; the old one stops working
  trainer [list] | show ID [--parameters-out FILE] [--card-out FILE] | job ID
                                          spin trainers (docs/TRAINER.md); show: a generated trainer's
                                          residuals against its 6-DOF flights and its acceptance
  trainer load TRAINER.json               (operator) store a trainer parameter set
  trainer acceptance --trainer ID --card CARD.json|generated [--seeds N]
                                          fly a trainer card's items for seeds 1..N (default 20);
                                          exit 1 if the card fails
  trainer generate --aircraft ID [--mass-case ID] [--direction right|left] [--altitude M] [--velocity M_S]
                   [--name NAME] [--aero-datasets ID,ID,... | --aero-configuration ID]
                   [--oscillation-tables ID,ID,ID] [--no-wait]
                                          (engineer) fit a trainer to the aircraft's 6-DOF flights on its data;
                                          a job: waits, then prints the residuals (exit 1 if the job fails)
                                          (one trainer flight: simulate --file with "dynamics": {"kind": "trainer"})
  get PATH                                any GET; the body as the server sent it

Exit status: 0 success, 1 the server refused (its problem detail is printed), 2 usage, 3 no connection.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace rotary::ctl;
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    Args all(args);
    if (all.take_switch("--help") || all.take_switch("-h") || args.empty()) {
      std::cout << usage;
      return args.empty() ? exit_usage : 0;
    }
    GlobalOptions g;
    g.url = all.take_flag("--url").value_or("");
    g.data_dir = all.take_flag("--data-dir").value_or("");
    g.token = all.take_flag("--token").value_or("");
    g.token_file = all.take_flag("--token-file").value_or("");
    g.role = all.take_flag("--role").value_or("");
    g.json = all.take_switch("--json");
    const std::string command = all.take_positional("command");
    return run_command(g, std::move(all), command);
  } catch (const CliError& e) {
    std::cerr << "rotaryctl: " << e.what() << "\n";
    return e.code();
  } catch (const std::exception& e) {
    std::cerr << "rotaryctl: " << e.what() << "\n";
    return exit_api;
  }
}
