# Emulated microphones: the paper's five (Cruz et al. 2015, Table II) in a simulated room.
#
# These are PHYSICALLY MOTIVATED EMULATIONS, NOT MEASUREMENTS of the paper's devices: the paper
# gives each microphone's name and polar pattern only. Every other value is a typical figure for
# a device of that class (USB condenser, boundary, headset electret, low-cost electret), chosen
# once from the device class and never adjusted to reproduce the paper's error rates.
#
# The signal chain (apprentice.systems.speech.microphone_model) and the mountings, free_field or
# boundary (a pressure-zone microphone lying on the table: its direct sound x 2 and its
# reverberant sound x sqrt 2 in pressure, physics constants only, nothing fitted), are explained
# in docs/speech.md ("Microphones").
#
# Patterns: omni, subcardioid, cardioid, supercardioid, hypercardioid (first-order family).
# Placements: `normal` is the device's usual working distance from the mouth; `1m` is 1 m.
room:
  dimensions_m: [6.0, 5.0, 3.0]
  rt60_s: 0.4                 # a furnished office or lab (offices are typically 0.3-0.6 s)
  max_image_order: 20
  talker_m: [2.0, 2.5, 1.6]   # the teacher's mouth; the microphone lies along +x from here
  speech_level_db_spl_at_1m: 60.0   # normal conversational speech
  noise_source_m: [4.6, 4.2, 0.8]   # e.g. a computer or the robot's fans, off-axis behind
  noise_level_db_spl_at_1m: 50.0
  noise_colour: pink          # pink (1/f) or white
  recording_level_dbfs: -26.0 # speech RMS at the normal placement, after the gain is set
microphones:
  snowflake:
    description: USB condenser desk microphone, cardioid
    pattern: cardioid
    mounting: free_field
    low_cut_hz: 35.0
    high_cut_hz: 18000.0
    self_noise_dba: 18.0
    converter_noise_dbfs: -90.0
    normal_distance_m: 0.3
  ub1:
    # Omni in the half-space above the table; the placement distance is the mouth-to-capsule
    # distance, as for the others.
    description: USB boundary microphone, omnidirectional
    pattern: omni
    mounting: boundary
    low_cut_hz: 50.0
    high_cut_hz: 16000.0
    self_noise_dba: 20.0
    converter_noise_dbfs: -88.0
    normal_distance_m: 0.4
  digital:
    description: digital (USB) handheld or desk microphone, supercardioid
    pattern: supercardioid
    mounting: free_field
    low_cut_hz: 80.0
    high_cut_hz: 15000.0
    self_noise_dba: 24.0
    converter_noise_dbfs: -85.0
    normal_distance_m: 0.2
  headset:
    description: headset boom electret, unidirectional (cardioid), close to the mouth
    pattern: cardioid
    mounting: free_field
    low_cut_hz: 100.0
    high_cut_hz: 10000.0
    self_noise_dba: 30.0
    converter_noise_dbfs: -80.0
    normal_distance_m: 0.04
  pro1:
    description: low-cost electret desk microphone, omnidirectional, built-in converter
    pattern: omni
    mounting: free_field
    low_cut_hz: 150.0
    high_cut_hz: 7000.0
    self_noise_dba: 34.0
    converter_noise_dbfs: -72.0
    normal_distance_m: 0.5
