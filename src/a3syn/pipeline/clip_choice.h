#pragma once
// Which of the asset's own clips fits a prompt, by a fixed keyword map (first rule whose
// keyword is a word of the prompt wins; a clip matches a rule when a word of its name (split
// at '_', digits and camelCase) starts with one of the rule's fragments, tried in order, the
// shortest such name first, file order on ties; "Death" is no "eat"):
//   graze, grazing, eat, eating, feed, feeding          -> eat, graze
//   run, running, gallop, galloping                     -> gallop, run
//   jump, jumping, leap, leaping, hop                   -> jump
//   lie, lying, lies, sleep, sleeping, asleep           -> lie, sleep, death (rigs' death clips end
//   lying) sit, sitting, sits                                  -> sit walk, walking, walks -> walk
//   otherwise                                           -> idle, then the first clip
// A rule without a matching clip falls through to idle, and the choice says so.
#include <string>
#include <vector>

namespace a3syn {

struct ClipPick {
  int clip = -1;          //!< index into the names, -1 when there are none
  std::string rule;       //!< the rule that matched ("jump"), or "idle"
  bool fallback = false;  //!< no rule matched the prompt, or its clips are missing
  std::string reason;     //!< one sentence for logs and the report
};

ClipPick pick_clip(const std::vector<std::string>& clip_names, const std::string& prompt);

}  // namespace a3syn
