kind: study
name: gradeability
description: >
  The steepest grade each drivetrain layout climbs at a steady 3 km/h crawl (first gear, low
  range) on clay, loam and sand, baseline tyres (1.9/3.3 bar) and 40:60 weight distribution:
  one stage per grade in 5 % steps until the driven wheels reach 90 % slip or the vehicle
  stops. Rated against the locked centre differential O-L-O = 100 % on each soil; the
  axle slips and throttle on the first grade not climbed name the limit (front axle, rear
  axle or engine). Not a thesis result: the question off-road users ask first, with the
  load transfer of the axle torque reactions.
base:
  vehicle: defender110
  soil: clay
  layout: O-L-O
  manoeuvre: {type: gradeability}
matrix:
  soil: [clay, loam, sand]
  layout: [O-O-O, O-L-O, O-VC-O, O-SS-O, O-SC-O, FWD, RWD]
metrics: [gradeability]
ratings:
  - {metric: max_grade_pct, reference: {layout: O-L-O}, group_by: [soil]}
figures:
  - ratings
  - {type: time_history, channels: [road_grade_pct, speed_kmh, slip_RL, throttle]}
