kind: case
name: drawbar
description: >
  Drawbar pull test of the Defender 110 (thesis 6.3.1): 15 km/h in first gear of the low
  range, the towing force growing until full slip, on clay with the centre differential
  locked (O-L-O, the reference layout of fig. 6.13) and the appendix A tyre pressures. The
  base case of the study example in the README; vary soil, layout and tyre pressures there.
vehicle: defender110
soil: clay
layout: O-L-O
manoeuvre: {type: drawbar_pull, speed_kmh: 15, gear: 1}
solver: {method: rk4, step_s: 0.001}
