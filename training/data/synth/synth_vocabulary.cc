// Names and caption phrases of the synthetic benchmark's labels (see synth_vocabulary.h).
#include "training/data/synth/synth_vocabulary.h"

#include <cstring>

namespace t2mx::synth {
namespace {

struct Entry {
  const char* name;
  const char* phrases[kPhrasesPerLabel];
};

const Entry kBody[kNumBodyActions] = {
    {"walk_forward", {"walks forward", "walks straight ahead", "strolls forward"}},
    {"walk_backward", {"walks backward", "steps backward", "walks in reverse"}},
    {"run", {"runs forward", "jogs forward", "runs ahead"}},
    {"walk_in_circle", {"walks in a circle", "walks around in a circle", "circles around"}},
    {"turn_left", {"turns left", "turns to the left", "turns towards the left"}},
    {"turn_right", {"turns right", "turns to the right", "turns towards the right"}},
    {"turn_around", {"turns around", "turns to face the other way", "spins around"}},
    {"jump", {"jumps", "jumps up", "hops in place"}},
    {"squat", {"squats", "squats down", "does a squat"}},
    {"sit_down", {"sits down", "takes a seat", "lowers into a seated position"}},
    {"stand_up", {"stands up", "gets up", "rises to standing"}},
    {"kick", {"kicks with {leg}", "kicks {leg} forward", "does a kick with {leg}"}},
    {"bow", {"bows", "takes a bow", "bows politely"}},
    {"wave", {"waves {arm}", "waves with {arm}", "waves hello with {arm}"}},
    {"raise_arm", {"raises {arm}", "lifts {arm} up", "puts {arm} up in the air"}},
    {"clap", {"claps", "applauds", "claps a few times"}},
    {"pick_up",
     {"picks something up with {arm}", "picks up an object with {arm}",
      "bends down and reaches with {arm} to pick something up"}},
    {"throw",
     {"throws something with {arm}", "throws an object with {arm}",
      "makes a throwing motion with {arm}"}},
    {"stretch", {"stretches", "stretches upwards", "does a stretch"}},
    {"dance", {"dances", "does a few dance steps", "dances in place"}},
    {"cheer", {"cheers", "celebrates", "cheers with joy"}},
    {"flinch", {"flinches", "recoils", "jerks back in fright"}},
};

const Entry kHand[kNumHandGestures] = {
    {"fist",
     {"makes a fist with {hand}", "clenches {hand} into a fist", "balls {hand} into a fist"}},
    {"open_palm", {"opens {hand}", "holds {hand} open", "shows an open palm with {hand}"}},
    {"point",
     {"points with {hand}", "points the index finger of {hand}", "points ahead with {hand}"}},
    {"thumbs_up",
     {"gives a thumbs up with {hand}", "shows a thumbs up with {hand}",
      "raises a thumb on {hand}"}},
    {"peace_sign",
     {"makes a peace sign with {hand}", "shows a v sign with {hand}",
      "forms a peace sign with {hand}"}},
    {"grasp", {"grasps with {hand}", "grips with {hand}", "closes {hand} in a grip"}},
    {"count_fingers",
     {"counts on the fingers of {hand}", "counts with {hand}", "counts off fingers on {hand}"}},
    {"finger_wiggle",
     {"wiggles the fingers of {hand}", "wiggles {hand}", "flutters the fingers of {hand}"}},
};

const Entry kFace[kNumFaceExpressions] = {
    {"happy", {"smiles", "looks happy", "grins"}},
    {"sad", {"looks sad", "looks unhappy", "wears a sad expression"}},
    {"angry", {"looks angry", "scowls", "glares angrily"}},
    {"surprised", {"looks surprised", "raises the eyebrows in surprise", "gasps in surprise"}},
    {"disgusted", {"looks disgusted", "wrinkles the nose in disgust", "grimaces in disgust"}},
    {"fearful", {"looks scared", "looks afraid", "looks frightened"}},
    {"neutral", {"keeps a neutral face", "keeps a straight face", "shows no expression"}},
    {"talking", {"talks", "speaks", "says something"}},
};

void replace_all(std::string* text, const char* key, const char* value) {
  const std::size_t key_length = std::strlen(key);
  for (std::size_t at = text->find(key); at != std::string::npos;
       at = text->find(key, at + std::strlen(value))) {
    text->replace(at, key_length, value);
  }
}

}  // namespace

const char* body_action_name(BodyAction action) {
  return kBody[static_cast<int>(action)].name;
}
const char* hand_gesture_name(HandGesture gesture) {
  return kHand[static_cast<int>(gesture)].name;
}
const char* face_expression_name(FaceExpression expression) {
  return kFace[static_cast<int>(expression)].name;
}

const char* part_name(Part part) {
  switch (part) {
    case Part::kLeftHand:
      return "left_hand";
    case Part::kRightHand:
      return "right_hand";
    case Part::kFace:
      return "face";
    case Part::kBody:
      break;
  }
  return "body";
}

const char* side_name(Side side) {
  switch (side) {
    case Side::kLeft:
      return "left";
    case Side::kRight:
      return "right";
    case Side::kBoth:
      return "both";
    case Side::kNone:
      break;
  }
  return "none";
}

const char* label_name(const SynthLabel& label) {
  switch (label.part) {
    case Part::kBody:
      return body_action_name(label.body());
    case Part::kLeftHand:
    case Part::kRightHand:
      return hand_gesture_name(label.gesture());
    case Part::kFace:
      break;
  }
  return face_expression_name(label.expression());
}

bool body_action_has_side(BodyAction action) {
  switch (action) {
    case BodyAction::kKick:
    case BodyAction::kWave:
    case BodyAction::kRaiseArm:
    case BodyAction::kPickUp:
    case BodyAction::kThrow:
      return true;
    default:
      return false;
  }
}

bool body_action_allows_both(BodyAction action) {
  return action == BodyAction::kRaiseArm;
}

const char* body_action_phrase(BodyAction action, int index) {
  return kBody[static_cast<int>(action)].phrases[index];
}
const char* hand_gesture_phrase(HandGesture gesture, int index) {
  return kHand[static_cast<int>(gesture)].phrases[index];
}
const char* face_expression_phrase(FaceExpression expression, int index) {
  return kFace[static_cast<int>(expression)].phrases[index];
}

std::string expand_phrase(const char* phrase, Side side) {
  std::string text = phrase;
  if (side == Side::kNone) return text;
  const bool both = side == Side::kBoth;
  const char* which = side == Side::kLeft ? "left" : "right";
  const std::string arm = both ? "both arms" : std::string("the ") + which + " arm";
  const std::string leg = both ? "both legs" : std::string("the ") + which + " leg";
  const std::string hand = both ? "both hands" : std::string("the ") + which + " hand";
  replace_all(&text, "{arm}", arm.c_str());
  replace_all(&text, "{leg}", leg.c_str());
  replace_all(&text, "{hand}", hand.c_str());
  return text;
}

}  // namespace t2mx::synth
