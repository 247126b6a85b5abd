// Two radars 200 km apart: the network the DDS layer's unit tests share.
#pragma once

#include "ssrbias/core/options.hpp"

namespace ssrbias::test {

inline NetworkOptions TwoRadarNetwork() {
  NetworkOptions n;
  RadarSite a;
  a.id = "R1";
  RadarSite b;
  b.id = "R2";
  b.x_m = 200000.0;
  n.radars = {a, b};
  return n;
}

}  // namespace ssrbias::test
