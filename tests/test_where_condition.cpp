// check_where_condition: `flow-curve --where` is one expression pasted into `WHERE (...)`;
// what could end the statement or leave its parentheses is refused before it runs.
#include "store/where_condition.h"

#include <gtest/gtest.h>

#include <string>

#include "common/input_error.h"

namespace rheo {
namespace {

// The message of the InputError check_where_condition throws, or "" when it accepts.
std::string refusal(const std::string& where) {
  try {
    check_where_condition(where);
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--where");
    EXPECT_EQ(e.value(), where);
    return e.what();
  }
  return "";
}

TEST(WhereCondition, AcceptsOrdinaryConditions) {
  for (const std::string where :
       {"phi >= 0.5", "phi >= 0.5 AND mu = 0.1", "(phi > 0.4 OR phi < 0.2) AND replica = 0",
        "campaign IN ('a', 'b')", "abs(phi - 0.5) < 1e-9", "  phi  ", "-phi < -0.4",
        "phi / 2 > 0.2", "point_json ->> '$.mu' = 0.1"}) {
    EXPECT_EQ(refusal(where), "") << where;
  }
}

TEST(WhereCondition, AcceptsSeparatorsInsideStringsAndQuotedNames) {
  for (const std::string where :
       {"campaign = 'a;b'", "campaign = 'x -- y'", "campaign = '/* no comment */'",
        "campaign = 'it''s; fine'", "campaign = ')'", "campaign = '('", "\"phi\" > 0.4",
        "\"odd;name\" = 1", "`odd--name` = 1", "[odd)name] = 1", "[a;b] = 1",
        "campaign = \"say \"\"hi\"\"; then\""}) {
    EXPECT_EQ(refusal(where), "") << where;
  }
}

TEST(WhereCondition, RefusesASecondStatement) {
  EXPECT_NE(refusal("phi > 0; DROP TABLE runs").find("';' is not allowed"), std::string::npos);
  EXPECT_NE(refusal("1;").find("';' is not allowed"), std::string::npos);
  // A doubled quote does not end the literal; the ';' after the real end does count.
  EXPECT_NE(refusal("campaign = 'it''s'; SELECT 1").find("';'"), std::string::npos);
}

TEST(WhereCondition, RefusesComments) {
  EXPECT_NE(refusal("phi > 0 -- and the rest").find("comments ('--')"), std::string::npos);
  EXPECT_NE(refusal("phi > 0 /* x */").find("comments ('/*')"), std::string::npos);
  EXPECT_NE(refusal("phi > 0 --").find("comments ('--')"), std::string::npos);
}

TEST(WhereCondition, RefusesParenthesesThatEscapeOrDoNotClose) {
  EXPECT_NE(refusal("1) OR (1").find("unbalanced ')'"), std::string::npos);
  EXPECT_NE(refusal("phi > 0)").find("unbalanced ')'"), std::string::npos);
  EXPECT_NE(refusal(")(").find("unbalanced ')'"), std::string::npos);
  EXPECT_NE(refusal("(phi > 0").find("unbalanced '('"), std::string::npos);
  EXPECT_NE(refusal("((phi > 0)").find("unbalanced '('"), std::string::npos);
}

TEST(WhereCondition, RefusesUnterminatedQuotes) {
  for (const std::string where :
       {"campaign = 'a", "campaign = 'it''s", "\"phi > 0", "`phi > 0", "[phi > 0", "'"}) {
    EXPECT_NE(refusal(where).find("unterminated quote"), std::string::npos) << where;
  }
}

TEST(WhereCondition, RefusesAnEmptyCondition) {
  for (const std::string where : {"", " ", "\t\n"})
    EXPECT_NE(refusal(where).find("empty condition"), std::string::npos) << where;
}

TEST(WhereCondition, TheMessageSaysWhatToGive) {
  EXPECT_EQ(refusal("a;b"),
            "--where = a;b: ';' is not allowed (one condition, not statements); give one SQL "
            "condition on the results view, e.g. \"phi >= 0.5 AND mu = 0.1\"");
}

}  // namespace
}  // namespace rheo
