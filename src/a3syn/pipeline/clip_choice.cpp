#include "a3syn/pipeline/clip_choice.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace a3syn {
namespace {

struct Rule {
  const char* name;
  std::vector<std::string> words;
  std::vector<std::string> fragments;
};

const std::vector<Rule>& rules() {
  static const std::vector<Rule> r = {
      {"eat",
       {"graze", "grazing", "grazes", "eat", "eating", "eats", "feed", "feeding"},
       {"eat", "graze"}},
      {"gallop", {"run", "running", "runs", "gallop", "galloping", "gallops"}, {"gallop", "run"}},
      {"jump", {"jump", "jumping", "jumps", "leap", "leaping", "hop"}, {"jump"}},
      {"lie", {"lie", "lying", "lies", "sleep", "sleeping", "asleep"}, {"lie", "sleep", "death"}},
      {"sit", {"sit", "sitting", "sits"}, {"sit"}},
      {"walk", {"walk", "walking", "walks"}, {"walk"}},
  };
  return r;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::set<std::string> words_of(const std::string& prompt) {
  std::set<std::string> out;
  std::string w;
  for (char c : lower(prompt) + " ") {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      w += c;
    } else if (!w.empty()) {
      out.insert(w);
      w.clear();
    }
  }
  return out;
}

//! Lower-case words of a clip name, split at non-letters and camelCase ("WalkJump" -> walk, jump).
std::vector<std::string> name_words(const std::string& name) {
  std::vector<std::string> out;
  std::string w;
  for (std::size_t i = 0; i <= name.size(); ++i) {
    const unsigned char c = i < name.size() ? static_cast<unsigned char>(name[i]) : ' ';
    const bool boundary =
        !std::isalpha(c) ||
        (std::isupper(c) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1])));
    if (boundary && !w.empty()) {
      out.push_back(w);
      w.clear();
    }
    if (std::isalpha(c)) w += static_cast<char>(std::tolower(c));
  }
  return out;
}

bool matches(const std::string& name, const std::string& fragment) {
  for (const std::string& w : name_words(name))
    if (w.rfind(fragment, 0) == 0) return true;
  return false;
}

int find_clip(const std::vector<std::string>& names, const std::vector<std::string>& fragments) {
  for (const std::string& f : fragments) {
    int best = -1;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (matches(names[i], f) && (best < 0 || names[i].size() < names[best].size()))
        best = static_cast<int>(i);
    if (best >= 0) return best;
  }
  return -1;
}

}  // namespace

ClipPick pick_clip(const std::vector<std::string>& names, const std::string& prompt) {
  ClipPick p;
  if (names.empty()) {
    p.fallback = true;
    p.rule = "none";
    p.reason = "the asset has no clips: proposing its rest pose";
    return p;
  }
  const std::set<std::string> words = words_of(prompt);
  std::string unmatched;
  for (const Rule& r : rules()) {
    const auto hit = std::find_if(r.words.begin(), r.words.end(),
                                  [&](const std::string& w) { return words.count(w) > 0; });
    if (hit == r.words.end()) continue;
    const int c = find_clip(names, r.fragments);
    if (c >= 0) {
      p.clip = c;
      p.rule = r.name;
      p.reason =
          "the prompt says '" + *hit + "', clip '" + names[c] + "' matches rule '" + r.name + "'";
      return p;
    }
    if (unmatched.empty()) unmatched = *hit;
  }
  p.fallback = true;
  p.rule = "idle";
  p.clip = find_clip(names, {"idle"});
  const std::string why = unmatched.empty()
                              ? "no keyword of the clip map is in the prompt"
                              : "the prompt says '" + unmatched + "' but no clip matches it";
  if (p.clip < 0) {
    p.clip = 0;
    p.reason = why + "; the asset has no idle clip either, falling back to its first clip '" +
               names[0] + "'";
  } else {
    p.reason = why + "; falling back to the idle clip '" + names[p.clip] + "'";
  }
  return p;
}

}  // namespace a3syn
