#pragma once
// Identity of a point: a canonical JSON text of all its fields and a 64-bit FNV-1a hash
// of that text. The store keys results on the hash, so equal points (however the spec
// spelled them) share results and any changed field gives a new point.
#include <nlohmann/json.hpp>
#include <string>

#include "spec/dimensionless_point.h"

namespace rheo {

// All fields, keys sorted, no spaces, reals as %.17g (round-trip exact), integers as
// integers, timestep as "auto" or a number, -0 written as 0.
std::string canonical_point_json(const DimensionlessPoint& point);

// 16 lowercase hex digits of FNV-1a 64 over canonical_point_json(point).
std::string point_hash(const DimensionlessPoint& point);

// 16 lowercase hex digits of the 64-bit FNV-1a hash of `text`.
std::string fnv1a_64_hex(const std::string& text);

// The point's spec keys as the "base" of a one-point spec: parsing it gives this point
// back (replica 0), so its hash is the point's own when replica is 0 and it starts fresh
// or heads its chain (a chain's link is no spec key: the spec's order makes it).
nlohmann::ordered_json point_to_spec_base(const DimensionlessPoint& point);

// The same fields as a JSON object, plus replica and a continued point's continues_from,
// chain_phi and previous_phi (for storage and display; not canonical).
nlohmann::json point_to_json(const DimensionlessPoint& point);

}  // namespace rheo
