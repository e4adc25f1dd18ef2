#include "spec/json_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "cli/cli_runner.h"

namespace halfcar {
namespace {

using nlohmann::json;

// The message of the InputError `action` throws ("" if it throws none).
std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const json kFront = json::parse(R"({
  "damping": 1290, "ratio": 0.25, "count": 3, "half": 2.5, "flag": true, "name": "front",
  "law": "preview_lqr", "text": "730", "list": [1, 2], "nothing": null,
  "block": {"A": 1.5}, "huge": 1e12, "tiny": -1e12, "big_count": 1000000000000
})");

TEST(ObjectReader, ReadsValuesOfTheRightTypeAndRange) {
  ObjectReader r(kFront, "/vehicle/front");
  EXPECT_EQ(r.Number("damping", NumberRule::NonNegative()), 1290.0);
  EXPECT_EQ(r.Number("ratio", NumberRule::Closed(0, 1)), 0.25);
  EXPECT_EQ(r.Integer("count", NumberRule::Count(1, 64)), 3);
  EXPECT_TRUE(r.Boolean("flag"));
  EXPECT_EQ(r.String("name"), "front");
  EXPECT_EQ(r.Choice("law", {"passive", "preview_lqr"}), "preview_lqr");
  ObjectReader block = r.Object("block");
  EXPECT_EQ(block.path(), "/vehicle/front/block");
  EXPECT_EQ(block.Number("A", NumberRule::Positive()), 1.5);
  block.Finish();
  EXPECT_EQ(r.Value("list"), json::array({1, 2}));
}

TEST(ObjectReader, OrVariantsFallBackOnlyWhenTheKeyIsAbsent) {
  ObjectReader r(kFront, "/vehicle/front");
  EXPECT_EQ(r.NumberOr("absent", 7.5, NumberRule::Positive()), 7.5);
  EXPECT_EQ(r.NumberOr("damping", 7.5, NumberRule::Positive()), 1290.0);
  EXPECT_EQ(r.IntegerOr("absent", 9, NumberRule::Count(1)), 9);
  EXPECT_EQ(r.IntegerOr("count", 9, NumberRule::Count(1)), 3);
  EXPECT_FALSE(r.BooleanOr("absent", false));
  EXPECT_TRUE(r.BooleanOr("flag", false));
  EXPECT_EQ(r.StringOr("absent", "rear"), "rear");
  EXPECT_EQ(r.StringOr("name", "rear"), "front");
  EXPECT_EQ(r.ChoiceOr("absent", "passive", {"passive", "preview_lqr"}), "passive");
  EXPECT_EQ(r.NumberOr("absent", 0.5), 0.5);
  EXPECT_EQ(r.IntegerOr("absent", -4), -4);
  EXPECT_EQ(r.Find("absent"), nullptr);
  // A present but invalid value is an error, not the fallback.
  EXPECT_EQ(ErrorOf([&] { r.NumberOr("damping", 1.0, NumberRule::Closed(0, 1000)); }),
            "/vehicle/front/damping: 1290 is not allowed (expected a finite number in [0, 1000])");
  EXPECT_EQ(ErrorOf([&] { r.BooleanOr("name", true); }),
            "/vehicle/front/name: \"front\" is not allowed (expected true or false, found a "
            "string)");
}

TEST(ObjectReader, RangeAndTypeErrorsNameThePathTheValueAndTheRule) {
  ObjectReader r(kFront, "/vehicle/front");
  auto error = [&](auto read) { return ErrorOf([&] { read(r); }); };
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("damping", NumberRule::Closed(0, 1000)); }),
            "/vehicle/front/damping: 1290 is not allowed (expected a finite number in [0, 1000])");
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("ratio", {0.25, 1, true, false}); }),
            "/vehicle/front/ratio: 0.25 is not allowed (expected a finite number in (0.25, 1])");
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("text", NumberRule::Positive()); }),
            "/vehicle/front/text: \"730\" is not allowed (expected a finite number > 0, found a "
            "string)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("flag", NumberRule::Any()); }),
            "/vehicle/front/flag: true is not allowed (expected a finite number, found a "
            "boolean)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("nothing", NumberRule::Any()); }),
            "/vehicle/front/nothing: null is not allowed (expected a finite number, found null)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("list", NumberRule::Any()); }),
            "/vehicle/front/list: [1,2] is not allowed (expected a finite number, found an "
            "array)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Number("block", NumberRule::Any()); }),
            "/vehicle/front/block: {\"A\":1.5} is not allowed (expected a finite number, found "
            "an object)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Integer("half", NumberRule::Count(1, 64)); }),
            "/vehicle/front/half: 2.5 is not allowed (expected an integer in [1, 64])");
  EXPECT_EQ(error([](ObjectReader& o) { o.Integer("damping", NumberRule::Count(1, 64)); }),
            "/vehicle/front/damping: 1290 is not allowed (expected an integer in [1, 64])");
  // Integer makes any rule an integer one.
  EXPECT_EQ(error([](ObjectReader& o) { o.Integer("half", NumberRule::Positive()); }),
            "/vehicle/front/half: 2.5 is not allowed (expected an integer > 0)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Boolean("count"); }),
            "/vehicle/front/count: 3 is not allowed (expected true or false, found a number)");
  EXPECT_EQ(error([](ObjectReader& o) { o.String("count"); }),
            "/vehicle/front/count: 3 is not allowed (expected a string, found a number)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Choice("name", {"passive", "preview_lqr"}); }),
            "/vehicle/front/name: \"front\" is not allowed (expected one of \"passive\", "
            "\"preview_lqr\")");
  EXPECT_EQ(error([](ObjectReader& o) { o.Choice("count", {"passive"}); }),
            "/vehicle/front/count: 3 is not allowed (expected a string, found a number)");
  EXPECT_EQ(error([](ObjectReader& o) { o.Object("damping"); }),
            "/vehicle/front/damping: 1290 is not allowed (expected an object, found a number)");
}

TEST(ObjectReader, NonObjectDocumentIsRejectedAtTheRoot) {
  EXPECT_EQ(ErrorOf([] { ObjectReader(json::array({1}), ""); }),
            "/: [1] is not allowed (expected an object, found an array)");
}

TEST(ObjectReader, MissingKeysNameTheirParent) {
  ObjectReader r(kFront, "/vehicle/front");
  EXPECT_EQ(ErrorOf([&] { r.Number("stiffness", NumberRule::Positive()); }),
            "/vehicle/front/stiffness: missing (required in /vehicle/front)");
  EXPECT_EQ(ErrorOf([&] { r.Object("bouc_wen"); }),
            "/vehicle/front/bouc_wen: missing (required in /vehicle/front)");
  EXPECT_EQ(ErrorOf([&] { r.Value("x"); }), "/vehicle/front/x: missing (required in /vehicle/front)");
  const json empty = json::object();  // the reader keeps a reference: no temporary
  ObjectReader root(empty, "");
  EXPECT_EQ(ErrorOf([&] { root.String("vehicle"); }),
            "/vehicle: missing (required in the document)");
}

TEST(ObjectReader, FinishRejectsTheFirstKeyNeverRead) {
  const json object = {{"roughness", 1e-5}, {"speed", 20}, {"a/b", 1}};
  {
    ObjectReader r(object, "/road");
    r.Number("roughness", NumberRule::Positive());
    r.Number("speed", NumberRule::Positive());
    r.Find("a/b");
    EXPECT_NO_THROW(r.Finish());
  }
  {
    ObjectReader r(object, "/road");
    r.Number("roughness", NumberRule::Positive());
    // Has asks without consuming; the unknown key's token is escaped in the path.
    EXPECT_TRUE(r.Has("speed"));
    r.Number("speed", NumberRule::Positive());
    EXPECT_TRUE(r.Has("a/b"));
    EXPECT_EQ(ErrorOf([&] { r.Finish(); }),
              "/road/a~1b: unknown key (not part of the spec; check spelling)");
  }
  {
    // A value that failed its check still counts as read: Finish is about spelling.
    ObjectReader r(object, "/road");
    ErrorOf([&] { r.String("speed"); });
    r.Number("roughness", NumberRule::Any());
    r.Value("a/b");
    EXPECT_NO_THROW(r.Finish());
  }
}

TEST(PointerToken, EscapesTildeAndSlashPerRfc6901) {
  EXPECT_EQ(PointerToken("damping"), "damping");
  EXPECT_EQ(PointerToken("a/b"), "a~1b");
  EXPECT_EQ(PointerToken("a~b"), "a~0b");
  // ~ first, so that an escaped "/" is not escaped again: "~1" -> "~01", not "~1" or "~011".
  EXPECT_EQ(PointerToken("~1"), "~01");
  EXPECT_EQ(PointerToken("/~/"), "~1~0~1");
  EXPECT_EQ(PointerToken(""), "");
  ObjectReader r(json::object(), "/x");
  EXPECT_EQ(r.PathOf("m~n/o"), "/x/m~0n~1o");
}

TEST(Render, CompactJsonCutAt60Characters) {
  EXPECT_EQ(Render(json(1290)), "1290");
  EXPECT_EQ(Render(json(0.5)), "0.5");
  EXPECT_EQ(Render(json("730")), "\"730\"");
  EXPECT_EQ(Render(json::parse(R"({"beta": -1, "gamma": 0})")), R"({"beta":-1,"gamma":0})");
  const std::string sixty(58, 'x');  // with its quotes exactly 60: kept
  EXPECT_EQ(Render(json(sixty)), "\"" + sixty + "\"");
  const std::string long_text(100, 'y');
  const std::string cut = Render(json(long_text));
  EXPECT_EQ(cut, "\"" + std::string(56, 'y') + "...");
  EXPECT_EQ(cut.size(), 60u);
  // Non-finite doubles (which JSON cannot spell) by name, not "null".
  EXPECT_EQ(Render(json(std::numeric_limits<double>::quiet_NaN())), "nan");
  EXPECT_EQ(Render(json(std::numeric_limits<double>::infinity())), "inf");
  EXPECT_EQ(Render(json(-std::numeric_limits<double>::infinity())), "-inf");
}

TEST(CheckNumber, NonFiniteValuesAreNotAllowed) {
  EXPECT_EQ(ErrorOf([] {
              CheckNumber(json(std::numeric_limits<double>::quiet_NaN()), "/x", NumberRule::Any());
            }),
            "/x: nan is not allowed (expected a finite number)");
  EXPECT_EQ(ErrorOf([] {
              CheckNumber(json(std::numeric_limits<double>::infinity()), "/x",
                          NumberRule::AtLeast(0));
            }),
            "/x: inf is not allowed (expected a finite number >= 0)");
  EXPECT_EQ(ErrorOf([] { Fail("", json(1), "nothing"); }),
            "/: 1 is not allowed (expected nothing)");
}

// Integers an int cannot hold are an error here, never a silently clamped value that an
// Options::IsValid would then accept.
TEST(ObjectReader, TypeOnlyReadsTakeAnyFiniteNumberAndIntegersThatFitAnInt) {
  ObjectReader r(kFront, "/l");
  EXPECT_EQ(r.NumberOr("huge", 0.0), 1e12);
  EXPECT_EQ(ErrorOf([&] { r.IntegerOr("huge", 0); }),
            "/l/huge: 1000000000000.0 is not allowed (expected an integer in [-2147483648, "
            "2147483647])");
  EXPECT_EQ(ErrorOf([&] { r.IntegerOr("tiny", 0); }),
            "/l/tiny: -1000000000000.0 is not allowed (expected an integer in [-2147483648, "
            "2147483647])");
  EXPECT_EQ(ErrorOf([&] { r.IntegerOr("big_count", 0); }),
            "/l/big_count: 1000000000000 is not allowed (expected an integer in [-2147483648, "
            "2147483647])");
  EXPECT_EQ(r.IntegerOr("count", 0), 3);
  EXPECT_EQ(ErrorOf([&] { r.IntegerOr("half", 0); }),
            "/l/half: 2.5 is not allowed (expected an integer in [-2147483648, 2147483647])");
  EXPECT_EQ(ErrorOf([&] { r.NumberOr("text", 0.0); }),
            "/l/text: \"730\" is not allowed (expected a finite number, found a string)");
}

// An integer read under a rule wider than int (the spec readers use Count(-1e18, 1e18) and
// leave the range to IsValid) must not overflow the conversion to int.
TEST(ObjectReader, RuleBasedIntegerClampsIntoIntLikeTheTypeOnlyRead) {
  ObjectReader r(kFront, "/monte_carlo");
  const NumberRule wide = NumberRule::Count(-1e18, 1e18);
  EXPECT_EQ(r.Integer("huge", wide), std::numeric_limits<int>::max());
  EXPECT_EQ(r.IntegerOr("tiny", 0, wide), std::numeric_limits<int>::min());
}

// Options::IsValid messages name a key relative to the object (and print the value as the
// program holds it); Reject turns them into the spec's path and the spec's own text.
TEST(ObjectReader, RejectMapsAnIsValidMessageOntoTheSpec) {
  const json object = json::parse(R"({"max_iterations": 1e12, "damping": 0.0,
                                      "bounds": {"n": [3, 2], "a/b": 1}})");
  ObjectReader r(object, "/linearization");
  auto rejected = [&](const std::string& why) { return ErrorOf([&] { r.Reject(why); }); };
  // The spec wrote 1e12; the message's value is replaced by the spec's own text.
  EXPECT_EQ(rejected("max_iterations: 2147483647 is not allowed (expected an integer in [1, "
                     "100000])"),
            "/linearization/max_iterations: 1000000000000.0 is not allowed (expected an integer "
            "in [1, 100000])");
  EXPECT_EQ(rejected("damping: 0 is not allowed (expected a finite number in (0, 1])"),
            "/linearization/damping: 0.0 is not allowed (expected a finite number in (0, 1])");
  // A relative pointer, into an object and an array.
  EXPECT_EQ(rejected("bounds/n: [3, 2] is not allowed (expected lower < upper)"),
            "/linearization/bounds/n: [3,2] is not allowed (expected lower < upper)");
  EXPECT_EQ(rejected("bounds/n/0: 3 is not allowed (expected <= 2)"),
            "/linearization/bounds/n/0: 3 is not allowed (expected <= 2)");
  // Not in the spec (a default, an index past the end): the message's own value stays.
  EXPECT_EQ(rejected("tolerance: 1 is not allowed (expected a finite number in [1e-15, 0.01])"),
            "/linearization/tolerance: 1 is not allowed (expected a finite number in [1e-15, "
            "0.01])");
  EXPECT_EQ(rejected("bounds/n/5: 7 is not allowed (expected x)"),
            "/linearization/bounds/n/5: 7 is not allowed (expected x)");
  // Other message shapes keep their text after the path.
  EXPECT_EQ(rejected("damping: must be set with method damped"),
            "/linearization/damping: must be set with method damped");
  EXPECT_EQ(rejected("nothing to estimate"), "/linearization: nothing to estimate");
  const json empty = json::object();  // the reader keeps a reference: no temporary
  ObjectReader root(empty, "");
  EXPECT_EQ(ErrorOf([&] { root.Reject("nothing to estimate"); }), "/: nothing to estimate");
}

// A range stated once reads the same whether the reader checks it or an IsValid does.
TEST(ObjectReader, RejectedCheckSettingReadsLikeTheReadersOwnCheck) {
  const json object = {{"anderson_mixing", 1.5}};
  const NumberRule rule{0, 1, true, false};
  std::string why;
  ASSERT_FALSE(CheckSetting("anderson_mixing", object["anderson_mixing"].get<double>(), rule, &why));
  ObjectReader r(object, "/linearization");
  const std::string from_is_valid = ErrorOf([&] { r.Reject(why); });
  const std::string from_reader = ErrorOf([&] { r.Number("anderson_mixing", rule); });
  EXPECT_EQ(from_is_valid, from_reader);
  EXPECT_EQ(from_reader,
            "/linearization/anderson_mixing: 1.5 is not allowed (expected a finite number in (0, "
            "1])");
}

TEST(ReadJsonFile, MissingFileIsAnInputErrorNamingIt) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("halfcar_no_such_" + testing::UniqueTag() + ".json"))
                               .string();
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(file); }),
            file + ": cannot open file (missing or unreadable)");
}

// A directory is bad input like a missing file (exit 2), not an internal error.
TEST(ReadJsonFile, DirectoryIsAnInputErrorNamingIt) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("halfcar_dir_" + testing::UniqueTag() + ".json");
  std::filesystem::create_directories(dir);
  EXPECT_EQ(ErrorOf([&] { ReadJsonFile(dir.string()); }),
            dir.string() + ": cannot open file (a directory, not a JSON file)");
  std::filesystem::remove(dir);
}

TEST(ReadJsonFile, SyntaxErrorNamesFileLineAndColumn) {
  // The stray ']' is the 8th character of line 3.
  const std::string file = testing::WriteTempFile("malformed.json", "{\n  \"a\": 1,\n  \"b\": ]\n}\n");
  const std::string message = ErrorOf([&] { ReadJsonFile(file); });
  EXPECT_EQ(message.rfind(file + ": malformed JSON: parse error at line 3, column 8: ", 0), 0u)
      << message;
  EXPECT_EQ(message.find("[json.exception"), std::string::npos) << message;  // prefix dropped
  EXPECT_EQ(message.find('\n'), std::string::npos);
  std::filesystem::remove(file);
}

TEST(ReadJsonFile, OverflowingNumberIsMalformedAtItsLineAndColumn) {
  // The number starts at the 9th character of line 2; a string holding the same digits
  // earlier in the file must not mislead the position.
  const std::string file = testing::WriteTempFile(
      "overflow.json", "{\"note\": \"1e999\",\n  \"a\": [1e999]}");
  const std::string message = ErrorOf([&] { ReadJsonFile(file); });
  EXPECT_EQ(message, file + ": malformed JSON: number overflow parsing '1e999' at line 2, "
                            "column 9 (numbers must be finite doubles)");
  EXPECT_EQ(ErrorOf([] { ParseJsonText("-2e400", "x.json"); }),
            "x.json: malformed JSON: number overflow parsing '-2e400' at line 1, column 1 "
            "(numbers must be finite doubles)");
  std::filesystem::remove(file);
}

// Found by fuzzing the fit spec (fuzz/corpus/fit/regression_file_name_too_long.json): a file
// name beyond the system's limit made std::filesystem throw, which ended as an internal error.
TEST(IsRegularFile, NamesTheSystemRejectsAreNoFileInsteadOfAnError) {
  const std::string good = testing::WriteTempFile("exists.json", "{}");
  EXPECT_TRUE(IsRegularFile(good));
  EXPECT_FALSE(IsRegularFile(good + std::string(5000, 'x')));  // ENAMETOOLONG
  // With a NUL the system would see only the part before it, which exists.
  EXPECT_FALSE(IsRegularFile(good + std::string(1, '\0') + "rest"));
  EXPECT_FALSE(IsRegularFile(std::filesystem::temp_directory_path().string()));  // a directory
  std::filesystem::remove(good);
}

TEST(ParseJsonText, NestingIsLimitedBeforeAnyRecursiveWalk) {
  const std::string deep = std::string(65, '[') + std::string(65, ']');
  EXPECT_EQ(ErrorOf([&] { ParseJsonText(deep, "deep.json"); }),
            "deep.json: malformed JSON: nested deeper than 64 levels (a spec needs fewer than 10)");
  const std::string fine = std::string(64, '[') + std::string(64, ']');
  EXPECT_NO_THROW(ParseJsonText(fine, "fine.json"));
  // A million levels fail the same way instead of exhausting the stack.
  EXPECT_NE(ErrorOf([] { ParseJsonText(std::string(1000000, '['), "m.json"); }).find("nested"),
            std::string::npos);
}

TEST(ParseJsonText, ByteOrderMarkIsSkippedAndTruncationIsASyntaxError) {
  EXPECT_EQ(ParseJsonText("\xEF\xBB\xBF{\"a\": 1}", "bom.json"), json::parse(R"({"a": 1})"));
  EXPECT_EQ(ErrorOf([] { ParseJsonText("{\"a\": [1, 2", "cut.json"); })
                .rfind("cut.json: malformed JSON: parse error at line 1, column 12: ", 0),
            0u);
}

TEST(ReadJsonFile, ReadsAWellFormedFile) {
  const std::string file = testing::WriteTempFile("good.json", R"({"a": [1, 2.5, "x"]})");
  EXPECT_EQ(ReadJsonFile(file), json::parse(R"({"a": [1, 2.5, "x"]})"));
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace halfcar

namespace halfcar {
namespace {

// 2^53 + 1 has no double: read as 2^53 it would make two seeds one.
TEST(ObjectReader, IntegersBeyondTwoToThe53AreRejectedNotRounded) {
  const nlohmann::json object = nlohmann::json::parse(
      R"({"exact": 9007199254740992, "over": 9007199254740993, "negative": -9007199254740993,
          "huge": 18446744073709551615})");
  ObjectReader r(object, "/monte_carlo");
  const NumberRule seeds = NumberRule::Count(-9007199254740992.0, 9007199254740992.0);
  EXPECT_EQ(r.Number("exact", seeds), 9007199254740992.0);
  for (const char* key : {"over", "negative"}) {
    const std::string what = ErrorOf([&] { r.Number(key, NumberRule::Count(-1e19, 1e19)); });
    EXPECT_NE(what.find(std::string("/monte_carlo/") + key), std::string::npos) << what;
    EXPECT_NE(what.find("integers beyond 2^53 = 9007199254740992 are not exactly representable"),
              std::string::npos)
        << what;
  }
  // Under a narrower rule the rule's own range is the message.
  const std::string what = ErrorOf([&] { r.Number("huge", NumberRule::Count(1, 100000)); });
  EXPECT_NE(what.find("expected an integer in [1, 100000]"), std::string::npos) << what;
}

}  // namespace
}  // namespace halfcar
