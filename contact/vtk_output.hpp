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

  struct Entry {
    double t;  // [s]
    int part;
    std::string file;
  };
  // What a checkpoint keeps, and how a resumed run takes it back: the series so far.
  const std::vector<Entry>& entries() const { return entries_; }
  long samples() const { return sample_; }
  void Resume(std::vector<Entry> entries, long samples) {
    entries_ = std::move(entries);
    sample_ = samples;
  }

 private:
  std::string dir_;
  std::vector<int> bodies_;  // bodies with meshes
  std::vector<Entry> entries_;
  long sample_ = 0;
};

}  // namespace mjm::contact
