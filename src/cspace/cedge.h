// C-edges: curves of double contacts, evaluated at any phi of their slab from their labels
// alone (DESIGN.md section 2, "C-edges"), with their derivative in phi for arc tangents.
// The contact faces come from the Model, which a reader of a CSpace artefact rebuilds from the
// task embedded in it (contact ids are assigned deterministically).
#pragma once

#include <cmath>
#include <string>

#include "cspace.pb.h"
#include "cspace/model.h"

namespace fmp::cspace {

struct CEdgeDef {
  fmp::v1::CEdge::Kind kind = fmp::v1::CEdge::KIND_UNSPECIFIED;
  int contact_a = -1, contact_b = -1;
  Vec2 static_point, manipulated_point;  // KIND_VERTEX_VERTEX
};

// Classifies the double contact (a, b) whose slice vertex is `vertex` (in the task-local frame,
// Model::LocalFreeSliceAt) at phi: vertex-vertex
// when a static vertex and a manipulated vertex taking part in both contacts meet there, else
// face-face (face-bound, bound corner).
CEdgeDef MakeCEdge(const Model& model, int contact_a, int contact_b, double phi, Vec2 vertex);

// An orientation with its cosine and sine, computed once for every C-edge evaluated there.
struct Angle {
  explicit Angle(double phi_rad) : phi(phi_rad), cos(std::cos(phi_rad)), sin(std::sin(phi_rad)) {}
  double phi, cos, sin;
};

// The reference point of the C-edge at phi, and its derivative d/dphi. Both forms of Evaluate
// give the same bits.
Vec2 Evaluate(const Model& model, const CEdgeDef& e, double phi);
Vec2 Evaluate(const Model& model, const CEdgeDef& e, const Angle& phi);
Vec2 Derivative(const Model& model, const CEdgeDef& e, double phi);
// The same point in the task-local frame, from the local faces (what cspace-build decides on);
// both forms give the same bits.
Vec2 EvaluateLocal(const Model& model, const CEdgeDef& e, double phi);
Vec2 EvaluateLocal(const Model& model, const CEdgeDef& e, const Angle& phi);

// Point where faces a and b meet at phi (2x2 solve); false if singular.
bool SolveFaces(const Face& a, const Face& b, double phi, Vec2* p);
bool SolveFaces(const Face& a, const Face& b, const Angle& phi, Vec2* p);

// The limit of that point at an orientation where the faces are parallel (l'Hopital: the ratio of
// the derivatives of Cramer's numerators and determinant); false if the determinant has a double root.
bool SolveFacesLimit(const Face& a, const Face& b, double phi, Vec2* p);
bool SolveFacesLimit(const Face& a, const Face& b, const Angle& phi, Vec2* p);

// What is wrong with a C-edge an artefact holds, against the contact model of its task, or "": its
// contacts are indices into model.contacts(); its kind is that of two workspace bounds (a corner),
// one (face-bound) or none (vertex-vertex or face-face); a vertex-vertex C-edge's static_point is a
// static vertex and its manipulated_point a manipulated vertex of its contacts (the very doubles
// MakeCEdge copies from them).
std::string CEdgeMismatch(const Model& model, const fmp::v1::CEdge& e);

CEdgeDef FromProto(const fmp::v1::CEdge& p);
fmp::v1::CEdge ToProto(const CEdgeDef& e);

}  // namespace fmp::cspace
