// Looking at a decomposition from outside (cspace-query): locating a configuration in its cells,
// and sampling configurations inside every cell. The text formats are an interface that users and
// tests depend on (numbers %.17g, phi in rad, one item per line).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cspace.pb.h"
#include "cspace/model.h"
#include "cspace/sections.h"
#include "io/task.h"

namespace fmp::cspace {

class CSpaceIndex {
 public:
  // Rebuilds the contact model from the task embedded in the artefact. path is for messages.
  CSpaceIndex(const fmp::v1::CSpace& cspace, const std::string& path);
  CSpaceIndex(const CSpaceIndex&) = delete;
  CSpaceIndex& operator=(const CSpaceIndex&) = delete;

  struct Location {
    enum class Kind { kFree, kContact, kObstacle, kOutside } kind = Kind::kOutside;
    int id = -1;              // prism or item: the first one found (the text answer of cspace-query locate)
    std::vector<int> items;   // every C-item within kLocateContact (kContact)
    std::vector<int> prisms;  // every C-prism touched, in every slab whose range holds phi: a
                              // configuration on a cell side or a slab boundary is in all of them
                              // (with kContact: the prisms of its items first)
  };
  Location Locate(double x, double y, double phi) const;

  // `free <prism> x y phi` for per_cell configurations strictly inside each C-prism, then
  // `contact <item> x y phi` for per_cell on each C-item.
  std::string Sample(int per_cell, uint64_t seed) const;

  const Model& model() const { return *model_; }
  const Sections& sections() const { return *sections_; }
  const fmp::v1::CSpace& cspace() const { return cspace_; }
  // The task embedded in the artefact; its path is the artefact's.
  const io::TaskModel& task() const { return task_; }

 private:
  void CheckReferences(const std::string& path) const;
  const fmp::v1::CSpace& cspace_;
  io::TaskModel task_;
  std::unique_ptr<Model> model_;
  std::unique_ptr<Sections> sections_;
};

std::string LocationText(const CSpaceIndex::Location& loc);

}  // namespace fmp::cspace
