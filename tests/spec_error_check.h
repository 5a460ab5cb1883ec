#pragma once
// Shared by the spec tests (test_spec_control, test_spec_friction, test_spec_protocol,
// test_spec_warm_start): a spec that must be refused, with the field, the value and a part
// of the reason the InputError names.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"
#include "spec/campaign_spec.h"

namespace rheo::test {

inline void expect_spec_error(const nlohmann::ordered_json& spec, const std::string& field,
                              const std::string& value, const std::string& message_part) {
  try {
    parse_campaign_spec(spec.dump());
    ADD_FAILURE() << "no error for " << spec.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.value(), value) << e.what();
    EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
  }
}

}  // namespace rheo::test
