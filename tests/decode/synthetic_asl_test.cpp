// 3-D ASL letters on SYNTHETIC hands (issue 16's 3-D target: 97 % on letters that are library gestures, L 90 %).
// No shared 3-D capture has ASL letters (docs/decoding.md), so this measures what can be measured without one:
// the decoder's reading of the letters' handshapes across people's anatomy, not its agreement with any real
// signer. Each letter is a nominal pose written from the handshape's description (below), on the test FK
// hand (docs/reference/hand-kinematics.md sections 1, 2, 5). Every sample is another person and another
// repetition: hand size 0.84-1.13 x (adult hand lengths 160-215 mm against the 190 mm reference), each
// segment's length scaled on its own (sd 6 %), knuckles and thumb base moved (sd 2 mm per axis), every joint
// angle varied (sd 8 deg, spread sd 4 deg, the thumb's abduction sd 8 deg), a random 3-D rotation, half of
// them left hands, and 1 mm of Gaussian landmark noise. Assumed spreads, stated as such: they are of the
// order of the between-person spread of segment proportions and of how loosely a letter is formed, not
// measured on signers. Real trackers add what this cannot: landmarks that are not joint centres (section 9).
#include "decode/stream_decoder.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

struct Letter {
  std::string name, expected;  // expected: the library's answer, or "unknown" for a letter that is none
  HandPoseDeg pose;            // thumb CMC / MCP / IP flexion and abduction; fingers MCP / PIP / DIP and spread
  bool contact = false;        // thumb and index tips touch (F): those two digits vary by 3 deg, not 8 (below)
};

// Nominal handshapes. Curled C = MCP 85 / PIP 100 / DIP 67 (section 5).
std::vector<Letter> letters() {
  const FingerPose C{85, 100, 67, 0}, E0{0, 0, 0, 0};
  auto e = [](double r) { return FingerPose{0, 0, 0, r}; };
  return {
      // A: a fist, the thumb flexed a little at every joint and laid beside the index: its tip ends about 20 mm
      // radial of the index PIP (the FK puts it at (50, 109, 71) mm against the PIP's (28, 89, 50)).
      {"A", "fist", {FingerPose{30, 30, 30, -5}, C, C, C, C}},
      // S: a fist, the thumb folded across the fingers' middle phalanges (section 5's tuck).
      {"S", "fist", {FingerPose{20, 50, 40, -25}, C, C, C, C}},
      // B: the four fingers straight and together, the thumb folded across the palm.
      {"B", "four", {FingerPose{35, 55, 70, -30}, e(2), E0, e(-2), e(-4)}},
      // F: the index tip on the thumb tip (OK), the other three straight and a little spread.
      {"F", "OK", {FingerPose{25, 30, 30, 10}, FingerPose{40, 55, 37, 0}, e(0), e(-8), e(-15)}, true},
      // L: the thumb out at about 90 deg to the straight index, the others curled.
      {"L", "L", {FingerPose{0, 0, 0, 45}, e(0), C, C, C}},
      // V: index and middle straight and apart, the thumb over the curled ring and little fingers.
      {"V", "two", {FingerPose{20, 50, 40, -25}, e(15), e(-15), C, C}},
      // W: index, middle, ring straight and apart, the thumb over the curled little finger.
      {"W", "three", {FingerPose{20, 50, 40, -25}, e(15), e(0), e(-15), C}},
      // Y: thumb and little finger out, the others curled.
      {"Y", "call", {FingerPose{0, 0, 0, 40}, C, C, C, e(-25)}},
      // Letters that are no library gesture: their answer must be unknown.
      // C: every finger half-curled (PIP ~50, DIP ~35), the thumb opposite them.
      {"C",
       "unknown",
       {FingerPose{15, 15, 15, 10}, FingerPose{30, 50, 35, 5}, FingerPose{30, 50, 35, 0}, FingerPose{30, 50, 35, -5},
        FingerPose{30, 50, 35, -10}}},
      // X: the index raised and hooked (PIP 90, DIP 60, the MCP about straight), the others curled, the thumb
      // across them.
      {"X", "unknown", {FingerPose{20, 50, 40, -25}, FingerPose{5, 90, 60, 0}, C, C, C}},
      // E: the fingers bent at PIP and DIP with their tips resting on the thumb, folded under them.
      {"E",
       "unknown",
       {FingerPose{40, 55, 45, -45}, FingerPose{25, 105, 80, 0}, FingerPose{25, 105, 80, 0}, FingerPose{25, 105, 80, 0},
        FingerPose{25, 105, 80, 0}}},
  };
}

// One person's hand: segment lengths, knuckles and thumb base varied around the reference model.
HandModel person(uint64_t id) {
  HandModel m;
  const double size = 0.84 + 0.29 * hash_uniform(id, 0, 1);
  for (int f = 0; f < 5; ++f) {
    for (int k = 0; k < 3; ++k) m.length[f][k] *= size * (1 + 0.06 * hash_gaussian(id, 1, uint64_t(3 * f + k)));
    m.base[f] *= size;
    for (int k = 0; k < 3; ++k) m.base[f][k] += 2.0 * hash_gaussian(id, 2, uint64_t(3 * f + k));
  }
  return m;
}

// One repetition of a letter: every joint varied on its own. A contact is what the signer holds, not a joint
// angle: varied independently by 8 deg at each of six joints, the thumb and index tips of F would part by
// about 25 mm (sd), so those two digits vary by 3 deg (the tips stay within about a pad of each other).
HandPoseDeg vary(const HandPoseDeg& nominal, uint64_t id, bool contact) {
  HandPoseDeg p = nominal;
  for (int f = 0; f < 5; ++f) {
    auto g = [&](int k) { return hash_gaussian(id, 3, uint64_t(4 * f + k)); };
    const double sd = contact && f < 2 ? 3 : 8;
    p[f].a += sd * g(0);
    p[f].b += sd * g(1);
    p[f].c += sd * g(2);
    p[f].r += (f == 0 ? sd : std::min(sd, 4.0)) * g(3);
  }
  return p;
}

}  // namespace

TEST(SyntheticAsl, LettersThatAreLibraryGesturesAcrossAnatomy) {
  const DecodingLibrary lib = load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  const int samples = 400;
  int library_rows = 0, library_right = 0;
  std::map<std::string, double> right;
  const std::vector<Letter> all_letters = letters();
  for (size_t i = 0; i < all_letters.size(); ++i) {
    const Letter& letter = all_letters[i];
    std::map<std::string, int> answers;
    for (int s = 0; s < samples; ++s) {
      const uint64_t id = 1000003 * (i + 1) + uint64_t(s);
      Placement pl;
      pl.axis = V3d(hash_gaussian(id, 4, 0), hash_gaussian(id, 4, 1), hash_gaussian(id, 4, 2));
      pl.angle = 2 * kPi * hash_uniform(id, 4, 3);
      pl.mirror = s % 2 == 1;
      const Landmarks p =
          add_noise(place(pose_landmarks(vary(letter.pose, id, letter.contact), person(id)), pl), 0.001, id, 5);
      ++answers[decode_snapshot(lib, p).label];
    }
    right[letter.name] = double(answers[letter.expected]) / samples;
    if (letter.expected != kUnknownGesture) {
      library_rows += samples;
      library_right += answers[letter.expected];
    }
    std::printf("[ %s -> %s ] %.1f %%:", letter.name.c_str(), letter.expected.c_str(), 100 * right[letter.name]);
    for (const auto& [label, n] : answers) std::printf(" %s %d", label.c_str(), n);
    std::printf("\n");
  }
  const double all = double(library_right) / library_rows;
  std::printf("[ library letters ] %.1f %% of %d\n", 100 * all, library_rows);
  EXPECT_GE(all, 0.97);
  EXPECT_GE(right["L"], 0.90);
  for (const char* negative : {"C", "X", "E"}) EXPECT_GE(right[negative], 0.60) << negative;
}
