# NASA's GTM T2 aerodynamic database, compiled into the binary so that rotaryd's
# default truth model needs no files at run time.
rotary_embed_large_files(rotary_gtm_data
  NAMESPACE rotary::data
  FUNCTION gtm_t2_files
  FILES
    gtm-t2/aircraft.json
    gtm-t2/static.csv
    gtm-t2/rotary_increment.csv
    gtm-t2/elevator_increment.csv
    gtm-t2/rudder_increment.csv
    gtm-t2/right_aileron_increment.csv
    gtm-t2/osc_roll_rate_increment.csv
    gtm-t2/osc_pitch_rate_increment.csv
    gtm-t2/osc_yaw_rate_increment.csv)
add_library(rotary::gtm_data ALIAS rotary_gtm_data)
