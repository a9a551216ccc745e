#pragma once
// Gravity: a uniform body acceleration g along -y, m/s^2. g = 0 turns it off; it is one add
// per grain and step, outside the contact loop.
namespace drumdem {

struct Gravity {
  double acceleration;  // g, m/s^2, along -y
};

}  // namespace drumdem
