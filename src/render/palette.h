// The colours of every fmp picture, defined once, so that the same thing has the same colour in
// every picture (a compliant arc, a compliant situation and a successful trial are one green).
// Pairs that must be told apart are colour-blind safe: blue / orange for free and contact (and
// for the two contact types), green / red-purple for the initial and goal configurations.
#pragma once

namespace fmp::render::palette {

// The task.
constexpr const char* kStaticFill = "#b9ad9f";   // the static objects S
constexpr const char* kStatic = "#5a4632";       // their outlines
constexpr const char* kManipulated = "#1f5fbf";  // M where it is (observed, in a trial)
constexpr const char* kInitial = "#1a9850";
constexpr const char* kGoal = "#c51b7d";

// The C-space (render slice, slices, graph).
constexpr const char* kObstacleFill = "#c9c9c9";  // the C-obstacle slice
constexpr const char* kPrismFill = "#e3eefa";
constexpr const char* kPrismStroke = "#8aa9cf";
constexpr const char* kPrismLabel = "#4a6a94";
constexpr const char* kTypeB = "#1f5fbf";      // a C-item of a type B contact (vertex of M on S)
constexpr const char* kTypeA = "#e06000";      // a C-item of a type A contact (vertex of S on M)
constexpr const char* kBoundItem = "#777";     // a side on a workspace bound
constexpr const char* kSmallFree = "#004c6d";  // the circle around a free component too small to see
constexpr const char* kGraphArc = "#6a3d9a";
constexpr const char* kGraphMidNode = "#6a3d9a";
constexpr const char* kGraphOverlapNode = "#b15928";

// Plans and their evaluation (render plan, config, commands).
constexpr const char* kFreeArc = "#1f5fbf";     // an unevaluated arc in free space
constexpr const char* kContactArc = "#e06000";  // an unevaluated arc in contact
constexpr const char* kCompliant = "#1a9641";
constexpr const char* kGuarded = "#e6a100";
constexpr const char* kAmbiguous = "#d7191c";
constexpr const char* kNotCompliant = "#d73027";   // a situation that is not compliant (render config)
constexpr const char* kPatch = "#7b3fb5";          // Find-Patches' patches
constexpr const char* kNodePose = "#6a6a6a";       // M at a path node
constexpr const char* kCommand = "#000";           // the commanded velocity
constexpr const char* kTcc = "#7b3fb5";            // a motion's TCC domain
constexpr const char* kAccommodation = "#d7191c";  // the accommodation direction v_f

// Execution (render execution, trials).
constexpr const char* kForce = "#d7191c";
constexpr const char* kDistance = "#1f5fbf";
constexpr const char* kMotionBoundary = "#777";  // where one motion ends and the next begins
constexpr const char* kSuccess = kCompliant;
constexpr const char* kOffGoal = kGuarded;
constexpr const char* kJammed = "#d7191c";
constexpr const char* kUnexpectedContact = "#7b3fb5";
constexpr const char* kExcessiveForce = "#8c510a";
constexpr const char* kTimeout = "#2c7bb6";
constexpr const char* kLeftWorkspace = "#f768a1";
constexpr const char* kRobotFailure = "#555555";
constexpr const char* kInfeasible = "#aaaaaa";

// The page.
constexpr const char* kViewFrame = "#888";  // the frame around a view
constexpr const char* kWarning = "#a00";    // notes about what was left out

}  // namespace fmp::render::palette
