#include "a3syn/bench/match_corruption.h"

#include <algorithm>
#include <map>

#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"

namespace a3syn {

void move_to_random_pixels(std::vector<VertexMatch>& matches, double fraction, int width,
                           int height, const std::vector<Vec2>& pool, std::mt19937& rng) {
  if (fraction <= 0.0) return;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (VertexMatch& m : matches) {
    if (!(uni(rng) < fraction)) continue;
    if (pool.empty()) {
      m.pixel = random_vec2(uni, rng).cwiseProduct(Vec2(width, height));
    } else {
      const std::size_t i =
          std::min(pool.size() - 1, static_cast<std::size_t>(uni(rng) * pool.size()));
      m.pixel = pool[i];
    }
  }
}

void jitter_pixels(std::vector<VertexMatch>& matches, double sigma, std::mt19937& rng) {
  if (sigma <= 0.0) return;
  std::normal_distribution<double> g(0.0, sigma);
  for (VertexMatch& m : matches) {
    const double dx = g(rng);
    m.pixel += Vec2(dx, g(rng));
  }
}

namespace {

//! The name with its side swapped, or empty when it names no side.
std::string other_side(const std::string& n) {
  const auto ends = [&](const std::string& s) {
    return n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0;
  };
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {".L", ".R"}, {"_L", "_R"}, {".l", ".r"}, {"_l", "_r"}}) {
    if (ends(a)) return n.substr(0, n.size() - a.size()) + b;
    if (ends(b)) return n.substr(0, n.size() - b.size()) + a;
  }
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"Left", "Right"}, {"left", "right"}, {"LEFT", "RIGHT"}}) {
    std::size_t p = n.find(a);
    if (p != std::string::npos) return n.substr(0, p) + b + n.substr(p + a.size());
    p = n.find(b);
    if (p != std::string::npos) return n.substr(0, p) + a + n.substr(p + b.size());
  }
  if (n.size() >= 2 && (n.back() == 'L' || n.back() == 'R')) {
    const char c = n[n.size() - 2];
    if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))
      return n.substr(0, n.size() - 1) + (n.back() == 'L' ? "R" : "L");
  }
  return {};
}

//! The name without a trailing "_<digits>" (exporters number joints: "b_LeftLeg01_015" and
//! "b_RightLeg01_019" are a pair).
std::string without_number(const std::string& n) {
  const std::size_t u = n.find_last_of('_');
  if (u == std::string::npos || u == 0 || u + 1 == n.size()) return n;
  for (std::size_t i = u + 1; i < n.size(); ++i)
    if (n[i] < '0' || n[i] > '9') return n;
  return n.substr(0, u);
}

}  // namespace

std::vector<int> left_right_partners(const std::vector<std::string>& names) {
  std::map<std::string, int> index;
  for (std::size_t b = 0; b < names.size(); ++b)
    index.emplace(without_number(names[b]), static_cast<int>(b));
  std::vector<int> out(names.size(), -1);
  for (std::size_t b = 0; b < names.size(); ++b) {
    const std::string o = other_side(without_number(names[b]));
    const auto it = o.empty() ? index.end() : index.find(o);
    if (it != index.end() && it->second != static_cast<int>(b)) out[b] = it->second;
  }
  return out;
}

int swap_limbs(std::vector<VertexMatch>& matches, const std::vector<int>& vertex_bone,
               const std::vector<int>& partner, double fraction, std::mt19937& rng) {
  if (fraction <= 0.0) return 0;
  const int B = static_cast<int>(partner.size());
  std::vector<Vec2> sum(B, Vec2::Zero());
  std::vector<int> count(B, 0);
  const auto bone_of = [&](const VertexMatch& m) {
    if (m.bone >= 0) return m.bone;
    if (m.vertex < 0 || m.vertex >= static_cast<int>(vertex_bone.size()))
      throw InvalidInput("swap_limbs: match of vertex " + std::to_string(m.vertex) +
                         " outside the skin");
    return vertex_bone[m.vertex];
  };
  for (const VertexMatch& m : matches) {
    const int b = bone_of(m);
    if (b < 0 || b >= B) continue;
    sum[b] += m.pixel;
    ++count[b];
  }
  // One draw per pair (lower index first) whether or not it is seen, so the draws of a view
  // do not depend on which bones happen to be visible.
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Vec2> shift(B, Vec2::Zero());
  int swapped = 0;
  for (int b = 0; b < B; ++b) {
    const int p = partner[b];
    if (p <= b) continue;
    const bool swap = uni(rng) < fraction;
    if (!swap || count[b] == 0 || count[p] == 0) continue;
    const Vec2 d = sum[p] / count[p] - sum[b] / count[b];
    shift[b] = d;
    shift[p] = -d;
    ++swapped;
  }
  for (VertexMatch& m : matches) {
    const int b = bone_of(m);
    if (b >= 0 && b < B) m.pixel += shift[b];
  }
  return swapped;
}

bool mirror_head_to_tail(VertexPixels& view, const std::vector<double>& along) {
  if (along.size() != view.pixel.size() || view.visible.size() != view.pixel.size())
    throw InvalidInput("mirror_head_to_tail: " + std::to_string(along.size()) +
                       " axis coordinates for " + std::to_string(view.pixel.size()) + " vertices");
  if (along.empty()) return false;
  std::vector<double> sorted = along;
  std::sort(sorted.begin(), sorted.end());
  const double lo = sorted[sorted.size() / 4], hi = sorted[sorted.size() - 1 - sorted.size() / 4];
  Vec2 head = Vec2::Zero(), tail = Vec2::Zero();
  int nh = 0, nt = 0;
  for (std::size_t v = 0; v < along.size(); ++v) {
    if (!view.visible[v]) continue;
    if (along[v] >= hi) {
      head += view.pixel[v];
      ++nh;
    } else if (along[v] <= lo) {
      tail += view.pixel[v];
      ++nt;
    }
  }
  if (nh == 0 || nt == 0) return false;
  head /= nh;
  tail /= nt;
  const Vec2 axis = head - tail;
  if (axis.norm() < 1.0) return false;
  const Vec2 a = axis.normalized();
  const Vec2 mid = 0.5 * (head + tail);
  for (Vec2& p : view.pixel) p -= 2.0 * (p - mid).dot(a) * a;
  return true;
}

}  // namespace a3syn
