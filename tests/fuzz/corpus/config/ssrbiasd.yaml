# ssrbiasd example configuration (docs/design.md "Configuration"): the paper's
# network, two SSRs 200 km apart on a flat system plane, 4 s scans.
#
#   ssrbiasd --config config/ssrbiasd.yaml
#
# Installed by `cmake --install` as <sysconfdir>/ssrbias/ssrbiasd.yaml
# (/etc/ssrbias for the /usr prefix) and run by deploy/ssrbiasd.service; an
# edited copy is never overwritten (the new default lands beside it as
# ssrbiasd.yaml.example). Relative paths are taken from this file's
# directory. Every key not shown has a documented default
# (docs/reference/configuration.md).
system:
  projection: flat              # the paper's 2-D model
radars:
  - id: R1                      # topics ssr/plots/R1 (in), ssr/bias/R1 (out)
    sac: 25
    sic: 11
    position: {x_m: -100000, y_m: 0}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000         # 256 NM
    scan_period_s: 4
  - id: R2
    sac: 25
    sic: 12
    position: {x_m: 100000, y_m: 0}
    sigma_range_m: 30
    sigma_azimuth_deg: 0.05
    max_range_m: 474000
    scan_period_s: 4
estimation:
  block_period_s: 60            # T: a block every 60 s of data time
  estimator: mse                # lse | mse | ekf
  scheme: 4                     # paper §6
  combination: bayes            # mean | bayes
transponder:
  enabled: true                 # per-aircraft transponder delay EKF (paper §7)
dds:
  domain_id: 0
  # Single host (front-ends, tracker and ssrbiasd on this machine, or no
  # multicast): shared memory + UDP on 127.0.0.1 only, unicast discovery.
  # For radar front-ends and a tracker on other hosts of the site LAN use
  # dds_profiles.xml (multicast discovery on every interface).
  profiles_file: dds_profiles_loopback.xml
  participant_profile: ssrbias_participant
  plots_topic_prefix: ssr/plots/
  tracks_topic: tracker/tracks
  corrected_topic: tracker/corrected_plots
  bias_topic_prefix: ssr/bias/
  status_topic: ssrbias/status      # ServiceStatus: counters, end-of-stream summary
  control_topic: ssrbias/control    # StreamControl: a replay's end of stream
state:
  # Installed configuration (cmake --install): the checkpoint is on, in the
  # systemd unit's StateDirectory; here (a development run) it is off.
  #   checkpoint: /var/lib/ssrbias/checkpoint
ops:
  metrics_listen: 127.0.0.1:9464  # /metrics (Prometheus) and /health; "" = off; 0.0.0.0:9464 for a remote Prometheus
  health_input_timeout_s: 30      # /health: inputs live while a plot came within 30 s
logging:
  level: info                   # trace|debug|info|warn|error|critical|off
  status_period_s: 10           # the status line: plots in/out, pairs, rejected, estimates ±σ
