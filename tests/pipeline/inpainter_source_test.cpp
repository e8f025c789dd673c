// The Inpainter-backed proposal source with a fake Inpainter: stage 1 sends the view and its
// mask at strength 1; stage 2 sends the four views tiled 2x2 with gamma and cuts the answer
// back into the right quadrants.
#include <gtest/gtest.h>

#include "a3syn/core/errors.h"
#include "a3syn/pipeline/inpainter_source.h"

using namespace a3syn;

namespace {

class FakeInpainter : public Inpainter {
 public:
  std::vector<InpaintRequest> requests;
  int answer_size = -1;  //!< > 0: answer a wrong size
  std::string describe() const override { return "fake"; }
  std::vector<Image> inpaint(const InpaintRequest& r) override {
    requests.push_back(r);
    const int w = answer_size > 0 ? answer_size : r.image.width;
    const int h = answer_size > 0 ? answer_size : r.image.height;
    Image out(w, h, 3, 0);
    // Each quadrant a different red value, the seed in green.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        out.at(x, y, 0) = static_cast<std::uint8_t>(10 * (1 + (y >= h / 2) * 2 + (x >= w / 2)));
        out.at(x, y, 1) = static_cast<std::uint8_t>(r.seed);
      }
    return {out};
  }
};

ProposalView view(int size, std::uint8_t shade) {
  ProposalView v;
  v.render = Image(size, size, 3, shade);
  v.mask = Image(size, size, 1, 255);
  return v;
}

}  // namespace

TEST(InpainterSource, StageOneInpaintsTheViewWithItsMask) {
  FakeInpainter fake;
  InpainterProposalSource src(fake);
  ProposalRequest r{1, 0, 0, {view(32, 7)}, "a dog", 1.0, {5, 6}};
  const std::vector<Proposal> p = src.propose(r);
  ASSERT_EQ(p.size(), 2u);
  ASSERT_EQ(fake.requests.size(), 2u);
  EXPECT_EQ(fake.requests[0].stage, 1);
  EXPECT_EQ(fake.requests[0].denoise, 1.0);
  EXPECT_EQ(fake.requests[0].seed, 5u);
  EXPECT_EQ(fake.requests[1].seed, 6u);
  EXPECT_EQ(fake.requests[0].prompt, "a dog");
  EXPECT_EQ(fake.requests[0].image.width, 32);
  EXPECT_EQ(fake.requests[0].mask.channels, 1);
  EXPECT_EQ(fake.requests[0].image.at(3, 3, 0), 7);
  ASSERT_EQ(p[1].images.size(), 1u);
  EXPECT_EQ(p[1].images[0].at(0, 0, 1), 6);
  EXPECT_TRUE(p[0].vertices.empty());  // images only
}

TEST(InpainterSource, StageTwoTilesDenoisesWithGammaAndUntiles) {
  FakeInpainter fake;
  InpainterProposalSource src(fake);
  ProposalRequest r{2,       1,   0,  {view(16, 1), view(16, 2), view(16, 3), view(16, 4)},
                    "a dog", 0.7, {9}};
  const std::vector<Proposal> p = src.propose(r);
  ASSERT_EQ(fake.requests.size(), 1u);
  const InpaintRequest& q = fake.requests[0];
  EXPECT_EQ(q.stage, 2);
  EXPECT_EQ(q.round, 1);
  EXPECT_DOUBLE_EQ(q.denoise, 0.7);
  EXPECT_EQ(q.image.width, 32);
  EXPECT_EQ(q.image.height, 32);
  EXPECT_EQ(q.mask.width, 32);
  // Row-major tiling: view 1 top right, view 2 bottom left.
  EXPECT_EQ(q.image.at(20, 2, 0), 2);
  EXPECT_EQ(q.image.at(2, 20, 0), 3);
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(p[0].images.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(p[0].images[k].width, 16);
    EXPECT_EQ(p[0].images[k].at(5, 5, 0), 10 * (k + 1)) << "quadrant " << k;
  }
}

TEST(InpainterSource, WrongSizesAreBackendErrorsAndWrongViewCountsBadInput) {
  FakeInpainter fake;
  fake.answer_size = 20;
  InpainterProposalSource src(fake);
  EXPECT_THROW(src.propose({1, 0, 0, {view(32, 1)}, "x", 1.0, {0}}), BackendError);
  EXPECT_THROW(src.propose({2, 0, 0, {view(16, 1), view(16, 1)}, "x", 0.8, {0}}), InvalidInput);
}
