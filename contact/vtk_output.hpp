// VTK output for ParaView: per output sample one PolyData file (.vtp, XML, ASCII) per body
// mesh in its current pose, with per-vertex and per-triangle contact pressure [Pa] and
// penetration [m], tied together by a time series (.pvd). Files go to OUT/vtk/.
#pragma once

#include <string>
#include <vector>

#include "mjm/core/simulator.hpp"

namespace mjm::contact {

class VtkSeriesWriter final : public SampleSink {
 public:
  VtkSeriesWriter(const Model& model, const std::string& out_dir);
  void Sample(const Model& model, const Data& data) override;
  // Writes OUT/vtk/series.pvd (atomically) listing every file written.
  void Finish();

 private:
  std::string dir_;
  std::vector<int> bodies_;  // bodies with meshes
  struct Entry {
    double t;
    int part;
    std::string file;
  };
  std::vector<Entry> entries_;
  long sample_ = 0;
};

}  // namespace mjm::contact
