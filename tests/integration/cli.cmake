# The command line shared by the three programs (apps/cli.hpp): --version,
# --help and a usage error for each, with the exit codes of docs/design.md
# "Command lines" (0 success, 2 bad usage; one line on stderr).
set(CLI_EXPECT ${CMAKE_CURRENT_LIST_DIR}/replay_expect.cmake)
function(cli_expect program name exit_code args)
  if(NOT TARGET ${program})
    return()
  endif()
  add_test(NAME cli.${program}.${name}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> "-DARGS=${args}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -DEXPECT_EXIT=${exit_code} ${ARGN} -P ${CLI_EXPECT})
  set_tests_properties(cli.${program}.${name} PROPERTIES LABELS cli)
endfunction()

foreach(program ssrbias-replay ssrbias-sim ssrbiasd ssrbias-asterix-bridge)
  # "ssrbias-replay 0.1.0 (git 40cbad2)": project version + build-time git revision.
  cli_expect(${program} version 0 "--version"
             "-DEXPECT_STDOUT=^${program} ${PROJECT_VERSION} \\(git [^ )]+\\)\n$" "-DEXPECT_STDERR=^$")
  cli_expect(${program} help 0 "--help"
             "-DEXPECT_STDOUT=^usage: ${program} --.*Options:.*--help.*--version.*Exit status: 0" "-DEXPECT_STDERR=^$")
  cli_expect(${program} short_help 0 "-h" "-DEXPECT_STDOUT=^usage: ${program} ")
  cli_expect(${program} unknown_option 2 "--no-such-option|x"
             "-DEXPECT_STDERR=^${program}: .* \\(see --help\\)\n$" -DONE_LINE=ON)
  cli_expect(${program} no_arguments 2 "" "-DEXPECT_STDERR=^${program}: --[a-z]+ is required \\(see --help\\)\n$"
             -DONE_LINE=ON)
endforeach()

# GNU conventions: --opt value and --opt=value; a missing value, an empty one.
cli_expect(ssrbias-sim unknown_option_named 2 "--scenario|s.yaml|--out|o|--bogus"
           "-DEXPECT_STDERR=^ssrbias-sim: unknown argument --bogus \\(see --help\\)\n$" -DONE_LINE=ON)
cli_expect(ssrbias-sim bad_seed 2 "--scenario=s.yaml|--out=o|--seed=-1"
           "-DEXPECT_STDERR=--seed: -1: must be an integer >= 0" -DONE_LINE=ON)
cli_expect(ssrbias-sim zero_plots 2 "--scenario|s.yaml|--out|o|--plots-only|0"
           "-DEXPECT_STDERR=--plots-only: 0: must be an integer > 0" -DONE_LINE=ON)
cli_expect(ssrbias-sim missing_value 2 "--scenario|s.yaml|--out"
           "-DEXPECT_STDERR=--out: 1 required DIR missing" -DONE_LINE=ON)
cli_expect(ssrbiasd unknown_option_named 2 "--config|c.yaml|--bogus"
           "-DEXPECT_STDERR=^ssrbiasd: unknown argument --bogus \\(see --help\\)\n$" -DONE_LINE=ON)
cli_expect(ssrbiasd empty_config 2 "--config="
           "-DEXPECT_STDERR=--config: 1 required C.yaml missing" -DONE_LINE=ON)
cli_expect(ssrbiasd bad_log_level 2 "--config=c.yaml|--log-level=loud"
           "-DEXPECT_STDERR=--log-level: loud: must be one of" -DONE_LINE=ON)
cli_expect(ssrbiasd missing_config_file 2 "--config=missing.yaml"
           "-DEXPECT_STDERR=^ssrbiasd: missing.yaml: cannot read: No such file or directory\n$" -DONE_LINE=ON)
cli_expect(ssrbias-replay equals_form 2 "--config=missing.yaml|--plots=p.csv"
           "-DEXPECT_STDERR=^ssrbias-replay: missing.yaml: cannot read" -DONE_LINE=ON)
cli_expect(ssrbias-replay flag_with_value 2 "--config=c.yaml|--plots=p.csv|--quiet=3"
           "-DEXPECT_STDERR=quiet was given a disallowed flag override" -DONE_LINE=ON)
cli_expect(ssrbias-replay negative_speed 2 "--config=c.yaml|--plots=p.csv|--dds|--speed=-1"
           "-DEXPECT_STDERR=--speed: -1: must be a number >= 0" -DONE_LINE=ON)
# Batches.
cli_expect(ssrbias-replay batch_too_large 2 "--config=c.yaml|--plots=p.csv|--dds|--batch=257"
           "-DEXPECT_STDERR=--batch.*257.*256" -DONE_LINE=ON)
cli_expect(ssrbias-replay batch_negative 2 "--config=c.yaml|--plots=p.csv|--dds|--batch=-1"
           "-DEXPECT_STDERR=--batch.*-1" -DONE_LINE=ON)
cli_expect(ssrbias-replay batch_without_dds 2 "--config=c.yaml|--plots=p.csv|--batch=8"
           "-DEXPECT_STDERR=--batch requires --dds" -DONE_LINE=ON)
cli_expect(ssrbias-replay negative_batch_span 2 "--config=c.yaml|--plots=p.csv|--dds|--batch-span=-1"
           "-DEXPECT_STDERR=--batch-span: -1: must be a number >= 0" -DONE_LINE=ON)
cli_expect(ssrbias-asterix-bridge batch_too_large 2 "--config=c.yaml|--listen=127.0.0.1:8600|--batch=300"
           "-DEXPECT_STDERR=--batch.*300.*256" -DONE_LINE=ON)
# ASTERIX options.
cli_expect(ssrbias-replay asterix_out_with_dds 2 "--config=c.yaml|--plots=p.csv|--dds|--asterix-out=o.ast"
           "-DEXPECT_STDERR=excludes" -DONE_LINE=ON)
cli_expect(ssrbias-replay asterix_source_alone 2 "--config=c.yaml|--plots=p.csv|--asterix-source=1/2"
           "-DEXPECT_STDERR=--asterix-source requires --asterix-out" -DONE_LINE=ON)
cli_expect(ssrbias-replay bad_asterix_source 2 "--config=c.yaml|--plots=p.csv|--asterix-out=o.ast|--asterix-source=300/1"
           "-DEXPECT_STDERR=expected SAC/SIC, each 0..255" -DONE_LINE=ON)
cli_expect(ssrbias-asterix-bridge listen_not_ipv4 2 "--config=c.yaml|--listen=localhost:8600"
           "-DEXPECT_STDERR=host must be a dotted IPv4 address" -DONE_LINE=ON)
cli_expect(ssrbias-asterix-bridge listen_port_zero 2 "--config=c.yaml|--listen=127.0.0.1:0"
           "-DEXPECT_STDERR=port must be an integer in 1..65535" -DONE_LINE=ON)
cli_expect(ssrbias-asterix-bridge bad_source 2 "--config=c.yaml|--listen=127.0.0.1:8600|--source=1-2"
           "-DEXPECT_STDERR=expected SAC/SIC, each 0..255" -DONE_LINE=ON)
cli_expect(ssrbias-asterix-bridge missing_config_file 2 "--config=missing.yaml|--listen=127.0.0.1:8600"
           "-DEXPECT_STDERR=^ssrbias-asterix-bridge: missing.yaml: cannot read: No such file or directory\n$" -DONE_LINE=ON)

# What the programs refuse after the command line, before any DDS entity
# exists (configs written here): one line, exit 2. ssrbias-replay offline
# and --dds open the same recording and refuse it in the same words.
set(_cli_radar "radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0}\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_flat.yaml "${_cli_radar}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_plots.csv "time_s,radar,range_m,azimuth_deg\n1.0,R1,100000,10\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_adsb_off.yaml "${_cli_radar}adsb:\n  enabled: false\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_state_unwritable.yaml "${_cli_radar}state:\n  checkpoint: no_such_dir/state.ckpt\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli_origin_pole.yaml
     "system:\n  projection: wgs84\n  origin: {lat_deg: 90, lon_deg: 0}\n"
     "radars:\n  - id: R1\n    position: {lat_deg: 50, lon_deg: 4, alt_m: 10}\n")
if(TARGET ssrbias_geo)
  set(_cli_projection "system.origin = \\(90.000000, 0.000000\\): latitude must be in \\(-90, 90\\), longitude finite")
else()
  set(_cli_projection "system.projection = wgs84: this build has no geo layer")
endif()
cli_expect(ssrbias-replay projection_refused 2 "--config=cli_origin_pole.yaml|--plots=p.csv"
           "-DEXPECT_STDERR=^ssrbias-replay: cli_origin_pole.yaml: ${_cli_projection}\n$" -DONE_LINE=ON)
cli_expect(ssrbiasd projection_refused 2 "--config=cli_origin_pole.yaml"
           "-DEXPECT_STDERR=^ssrbiasd: cli_origin_pole.yaml: ${_cli_projection}\n$" -DONE_LINE=ON)
cli_expect(ssrbiasd state_unwritable 2 "--config=cli_state_unwritable.yaml"
           "-DEXPECT_STDERR=^ssrbiasd: state.checkpoint [^ ]*no_such_dir/state.ckpt: cannot create [^ ]*: No such file or directory\n$"
           -DONE_LINE=ON)
set(_cli_adsb_off "^ssrbias-replay: cli_adsb_off.yaml: adsb.enabled = false: the ADS-B file a.csv would not be used \\(set adsb.enabled: true, or leave the file out\\)\n$")
cli_expect(ssrbias-replay adsb_disabled 2 "--config=cli_adsb_off.yaml|--plots=p.csv|--adsb=a.csv"
           "-DEXPECT_STDERR=${_cli_adsb_off}" -DONE_LINE=ON)
cli_expect(ssrbias-replay asterix_out_without_sac_sic 2 "--config=cli_flat.yaml|--plots=cli_plots.csv|--asterix-out=o.ast"
           "-DEXPECT_STDERR=^ssrbias-replay: cli_flat.yaml: radar \"R1\" has no sac/sic: --asterix-out needs them to write its plots as CAT048\n$"
           -DONE_LINE=ON)
if(TARGET ssrbias_dds)
  cli_expect(ssrbias-replay dds_adsb_disabled 2 "--config=cli_adsb_off.yaml|--plots=p.csv|--adsb=a.csv|--dds"
             "-DEXPECT_STDERR=${_cli_adsb_off}" -DONE_LINE=ON)
  cli_expect(ssrbias-replay dds_missing_plots 2 "--config=cli_flat.yaml|--plots=missing.csv|--dds"
             "-DEXPECT_STDERR=^ssrbias-replay: missing.csv: cannot open: No such file or directory\n$" -DONE_LINE=ON)
endif()
