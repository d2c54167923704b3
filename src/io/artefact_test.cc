// Artefact io (io/artefact.h): format detection, content digests, atomic writes, kind and
// lineage checks.
#include "io/artefact.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include "common/error.h"
#include "cspace.pb.h"
#include "fmp_version.h"
#include "task.pb.h"

namespace fmp::io {
namespace {

namespace fs = std::filesystem;
using fmp::v1::ARTEFACT_KIND_CSPACE;
using fmp::v1::ARTEFACT_KIND_GRAPH;
using fmp::v1::ARTEFACT_KIND_TASK;

// The exit code of the fmp::Error that f throws; kOk when it throws none.
ExitCode CodeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return ExitCode::kOk;
}

// The message of the fmp::Error that f throws; empty when it throws none.
std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

fmp::v1::Task SmallTask() {
  fmp::v1::Task t;
  t.set_name("small");
  auto* s = t.add_static_objects();
  s->set_name("floor");
  for (auto [x, y] : {std::pair{-50.0, -10.0}, {50.0, -10.0}, {50.0, 0.0}, {-50.0, 0.0}}) {
    auto* v = s->add_vertices();
    v->set_x(x);
    v->set_y(y);
  }
  t.mutable_initial()->set_x(0.1);  // not exact in binary: the round trips must keep it anyway
  t.mutable_initial()->set_phi_deg(15);
  t.mutable_uncertainty()->mutable_friction()->set_mu(0.3);
  return t;
}

// A fresh, empty directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = testing::TempDir() + "fmp_artefact_test.XXXXXX";
    char* made = mkdtemp(pattern.data());
    EXPECT_NE(made, nullptr);
    path_ = pattern;
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::set<std::string> Names() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(path_)) names.insert(entry.path().filename().string());
    return names;
  }

 private:
  fs::path path_;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteRaw(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

TEST(DetectFormatTest, BinaryWithHeader) {
  fmp::v1::Task t = SmallTask();
  *t.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "test", {});
  EXPECT_EQ(DetectFormat(Serialize(t, Format::kBinary)), Format::kBinary);
}

TEST(DetectFormatTest, TextFormat) {
  fmp::v1::Task t = SmallTask();
  *t.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "test", {});
  EXPECT_EQ(DetectFormat(Serialize(t, Format::kText)), Format::kText);
  EXPECT_EQ(DetectFormat("# a comment first\nname: \"x\"\n"), Format::kText);
  // A text file that starts with an empty line starts with the byte 0x0a, as binary does.
  EXPECT_EQ(DetectFormat("\nname: \"x\"\n"), Format::kText);
}

TEST(DetectFormatTest, Json) {
  fmp::v1::Task t = SmallTask();
  EXPECT_EQ(DetectFormat(Serialize(t, Format::kJson)), Format::kJson);
  EXPECT_EQ(DetectFormat(" \n\t{\"name\": \"x\"}"), Format::kJson);
}

TEST(DetectFormatTest, BinaryWithoutHeaderIsNotRecognised) {
  // As documented: binary is recognised by its fmp header; a header-less task is written by hand,
  // in text format.
  EXPECT_EQ(DetectFormat(Serialize(SmallTask(), Format::kBinary)), Format::kText);
}

TEST(ContentDigestTest, KnownValues) {
  // No content at all: the digest is SHA-256 of zero bytes.
  fmp::v1::Task empty;
  *empty.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "test", {});
  EXPECT_EQ(ContentDigest(empty), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // name "a" alone serializes as tag (2 << 3 | 2) = 0x12, length 1, 'a'; its SHA-256 is from
  // coreutils' sha256sum.
  fmp::v1::Task named;
  named.set_name("a");
  EXPECT_EQ(ContentDigest(named), "386b1a694c7f10924dd76075c849603eacafb8a88ae59a01ac7e38b7d4ee51cb");
}

TEST(ContentDigestTest, UnchangedByHeader) {
  fmp::v1::Task plain = SmallTask();
  fmp::v1::Task with_header = plain;
  *with_header.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "fmp-pb", {{"to", "binary"}});
  fmp::v1::Task other_header = plain;
  *other_header.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "someone-else", {});
  EXPECT_EQ(ContentDigest(with_header), ContentDigest(plain));
  EXPECT_EQ(ContentDigest(other_header), ContentDigest(plain));
  // ContentDigest works on a copy: the header is still there.
  EXPECT_EQ(with_header.header().producer(), "fmp-pb");
}

// Serialize writes the sealed binary artefact from one serialization of the message, behind room
// for the sealed header; it must be the bytes of the straightforward way: a copy, sealed,
// serialized deterministically. Unsealed, or sealed before with a digest shorter or longer than a
// SHA-256's 64 hex digits (the room then is too much or none).
TEST(SerializeTest, BinaryEqualsTheSealedCopySerialized) {
  for (const std::string& stale : {std::string(), std::string("stale"), std::string(64, 'f'), std::string(100, 'e')}) {
    fmp::v1::Task task = SmallTask();
    *task.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "test", {{"seed", "7"}});
    task.mutable_header()->set_payload_sha256(stale);
    fmp::v1::Task sealed = task;
    sealed.mutable_header()->set_payload_sha256(ContentDigest(task));
    std::string expected;
    {
      google::protobuf::io::StringOutputStream stream(&expected);
      google::protobuf::io::CodedOutputStream coded(&stream);
      coded.SetSerializationDeterministic(true);
      sealed.SerializeToCodedStream(&coded);
    }
    EXPECT_EQ(Serialize(task, Format::kBinary), expected) << "stale digest of " << stale.size() << " characters";
  }
  fmp::v1::Task plain = SmallTask();  // no header: the plain serialization
  EXPECT_EQ(Serialize(plain, Format::kBinary), plain.SerializeAsString());
}

TEST(SerializeTest, RefusesANonFiniteNumberDeepInside) {
  fmp::v1::CSpace cspace;
  cspace.add_slabs()->set_phi_end(0.5);
  EXPECT_TRUE(AllFinite(cspace));
  cspace.add_slabs()->set_phi_end(std::nan(""));
  EXPECT_FALSE(AllFinite(cspace));
  EXPECT_NE(MessageOf([&] { Serialize(cspace, Format::kBinary); }).find("slabs[1].phi_end"), std::string::npos);
  fmp::v1::CSpace inf;
  inf.add_prism_adjacency()->set_phi(-INFINITY);
  EXPECT_FALSE(AllFinite(inf));
  // A repeated double two singular messages down (the task's control's force loop).
  fmp::v1::CSpace deep;
  deep.mutable_task()->mutable_control()->mutable_force_loop()->add_robot_den(1.0);
  deep.mutable_task()->mutable_control()->mutable_force_loop()->add_robot_den(0.5);
  EXPECT_TRUE(AllFinite(deep));
  deep.mutable_task()->mutable_control()->mutable_force_loop()->set_robot_den(1, INFINITY);
  EXPECT_FALSE(AllFinite(deep));
}

TEST(ContentDigestTest, ChangedByContent) {
  fmp::v1::Task a = SmallTask();
  fmp::v1::Task b = a;
  b.mutable_static_objects(0)->mutable_vertices(2)->set_y(1e-9);
  EXPECT_NE(ContentDigest(a), ContentDigest(b));
  EXPECT_EQ(ContentDigest(a).size(), 64u);
}

TEST(ContentDigestTest, UnchangedByTextBinaryAndJsonRoundTrips) {
  fmp::v1::Task t = SmallTask();
  *t.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "test", {});
  const std::string digest = ContentDigest(t);
  for (Format format : {Format::kText, Format::kBinary, Format::kJson}) {
    fmp::v1::Task back;
    ParseAs("round-trip", Serialize(t, format), format, &back);
    EXPECT_EQ(ContentDigest(back), digest) << "format " << int(format);
    // And once more through text, from whatever the first format gave.
    fmp::v1::Task again;
    ParseAs("round-trip", Serialize(back, Format::kText), Format::kText, &again);
    EXPECT_EQ(ContentDigest(again), digest) << "format " << int(format) << " then text";
  }
}

TEST(WriteFileAtomicallyTest, WritesAndLeavesNoTemporaryFile) {
  TempDir dir;
  const std::string path = dir.File("out.pb");
  WriteFileAtomically(path, std::string("a\0b", 3), /*binary=*/true);
  EXPECT_EQ(ReadAll(path), std::string("a\0b", 3));
  EXPECT_EQ(dir.Names(), std::set<std::string>{"out.pb"});
  // Replacing an existing file.
  WriteFileAtomically(path, "second");
  EXPECT_EQ(ReadAll(path), "second");
  EXPECT_EQ(dir.Names(), std::set<std::string>{"out.pb"});
}

TEST(WriteFileAtomicallyTest, FailureLeavesNothing) {
  TempDir dir;
  // The directory of the output does not exist: the temporary file cannot be created.
  EXPECT_EQ(CodeOf([&] { WriteFileAtomically(dir.File("no-such-dir/out.pb"), "x"); }), ExitCode::kIoError);
  EXPECT_TRUE(dir.Names().empty());
  // The output is a non-empty directory: the temporary file is written, the rename fails, and the
  // temporary file is removed again.
  fs::create_directory(dir.File("taken"));
  WriteRaw(dir.File("taken/inside"), "y");
  EXPECT_EQ(CodeOf([&] { WriteFileAtomically(dir.File("taken"), "x"); }), ExitCode::kIoError);
  EXPECT_EQ(dir.Names(), std::set<std::string>{"taken"});
}

TEST(ReadFileBytesTest, MissingDirectoryEmpty) {
  TempDir dir;
  EXPECT_EQ(CodeOf([&] { ReadFileBytes(dir.File("missing")); }), ExitCode::kIoError);
  fs::create_directory(dir.File("sub"));
  EXPECT_EQ(CodeOf([&] { ReadFileBytes(dir.File("sub")); }), ExitCode::kIoError);
  WriteRaw(dir.File("empty"), "");
  EXPECT_EQ(CodeOf([&] { ReadFileBytes(dir.File("empty")); }), ExitCode::kIoError);
  WriteRaw(dir.File("one"), "1");
  EXPECT_EQ(ReadFileBytes(dir.File("one")), "1");
}

TEST(MakeHeaderTest, Fields) {
  fmp::v1::Header h = MakeHeader(ARTEFACT_KIND_CSPACE, "cspace-build", {{"step", "0.5"}});
  EXPECT_EQ(h.magic(), "fmp");
  EXPECT_EQ(h.kind(), ARTEFACT_KIND_CSPACE);
  EXPECT_EQ(h.schema_version(), 1u);
  EXPECT_EQ(h.producer(), "cspace-build");
  EXPECT_EQ(h.producer_version(), FMP_VERSION_STRING);
  ASSERT_EQ(h.options_size(), 1);
  EXPECT_EQ(h.options(0).name(), "step");
  EXPECT_EQ(h.options(0).value(), "0.5");
}

TEST(ReadArtefactTest, KindAndSchemaVersion) {
  TempDir dir;
  fmp::v1::Task t = SmallTask();
  // A hand-written task (no header) is accepted as a task.
  WriteRaw(dir.File("hand.txtpb"), Serialize(t, Format::kText));
  fmp::v1::Task read;
  ReadArtefact(dir.File("hand.txtpb"), ARTEFACT_KIND_TASK, &read);
  EXPECT_EQ(read.name(), "small");
  // ... but not as anything else.
  EXPECT_EQ(CodeOf([&] { ReadArtefact(dir.File("hand.txtpb"), ARTEFACT_KIND_CSPACE, &read); }), ExitCode::kWrongKind);
  // A binary task with its header is read back.
  *t.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "test", {});
  WriteRaw(dir.File("task.pb"), Serialize(t, Format::kBinary));
  fmp::v1::Task from_binary;
  ReadArtefact(dir.File("task.pb"), ARTEFACT_KIND_TASK, &from_binary);
  EXPECT_EQ(ContentDigest(from_binary), ContentDigest(t));
  // Expected a cspace, got a task.
  EXPECT_EQ(CodeOf([&] { ReadArtefact(dir.File("task.pb"), ARTEFACT_KIND_CSPACE, &read); }), ExitCode::kWrongKind);
  // A schema version this build does not know.
  t.mutable_header()->set_schema_version(2);
  WriteRaw(dir.File("v2.pb"), Serialize(t, Format::kBinary));
  EXPECT_EQ(MessageOf([&] { ReadArtefact(dir.File("v2.pb"), ARTEFACT_KIND_TASK, &read); }),
            "task schema version 2 is not the supported version 1");
  // A header with a kind but another magic.
  WriteRaw(dir.File("magic.txtpb"), "header { magic: \"xyz\" kind: ARTEFACT_KIND_TASK schema_version: 1 }\n");
  EXPECT_EQ(MessageOf([&] { ReadArtefact(dir.File("magic.txtpb"), ARTEFACT_KIND_TASK, &read); }),
            "header magic is 'xyz', not 'fmp'");
}

TEST(CheckLineageTest, MatchingInputPasses) {
  fmp::v1::Task task = SmallTask();
  fmp::v1::Header h = MakeHeader(ARTEFACT_KIND_CSPACE, "cspace-build", {});
  AddInput(&h, "task", ARTEFACT_KIND_TASK, "task.txtpb", task);
  ASSERT_EQ(h.inputs_size(), 1);
  EXPECT_EQ(h.inputs(0).sha256(), ContentDigest(task));
  EXPECT_EQ(CodeOf([&] { CheckLineage(h, "cspace.pb", "task", task, "task.txtpb"); }), ExitCode::kOk);
  // The same task with a header (converted by fmp-pb) is the same input.
  fmp::v1::Task converted = task;
  *converted.mutable_header() = MakeHeader(ARTEFACT_KIND_TASK, "fmp-pb", {});
  EXPECT_EQ(CodeOf([&] { CheckLineage(h, "cspace.pb", "task", converted, "task.pb"); }), ExitCode::kOk);
}

TEST(CheckLineageTest, MismatchThrowsWithBothDigests) {
  fmp::v1::Task task = SmallTask();
  fmp::v1::Header h = MakeHeader(ARTEFACT_KIND_CSPACE, "cspace-build", {});
  AddInput(&h, "task", ARTEFACT_KIND_TASK, "task.txtpb", task);
  fmp::v1::Task edited = task;
  edited.mutable_initial()->set_x(0.2);
  auto check = [&] { CheckLineage(h, "cspace.pb", "task", edited, "edited.txtpb"); };
  EXPECT_EQ(CodeOf(check), ExitCode::kLineageMismatch);
  const std::string message = MessageOf(check);
  EXPECT_NE(message.find(ContentDigest(task).substr(0, 16)), std::string::npos) << message;
  EXPECT_NE(message.find(ContentDigest(edited).substr(0, 16)), std::string::npos) << message;
  EXPECT_NE(message.find("edited.txtpb"), std::string::npos) << message;
}

TEST(CheckLineageTest, MissingRoleThrows) {
  fmp::v1::Task task = SmallTask();
  fmp::v1::Header h = MakeHeader(ARTEFACT_KIND_GRAPH, "graph-build", {});
  AddInput(&h, "cspace", ARTEFACT_KIND_CSPACE, "cspace.pb", task);
  EXPECT_EQ(CodeOf([&] { CheckLineage(h, "graph.pb", "task", task, "task.txtpb"); }), ExitCode::kLineageMismatch);
}

}  // namespace
}  // namespace fmp::io

namespace fmp::io {
namespace {

// Writing to a device must not replace it with a regular file (an atomic rename over /dev/null
// did exactly that).
TEST(WriteFileAtomicallyTest, WritesDevicesInPlace) {
  WriteFileAtomically("/dev/null", "bytes");
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

}  // namespace
}  // namespace fmp::io
