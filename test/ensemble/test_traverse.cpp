// Traverses: building them from folders and lists, the Nordland frame filter, aligning seasons,
// loading their images, and the errors a user can meet, each of which must name the file.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../support/error_message.hpp"
#include "../support/scratch_folder.hpp"
#include "neuroshard/core/error.hpp"
#include "neuroshard/ensemble/data_error.hpp"
#include "neuroshard/ensemble/traverse.hpp"

namespace ns = neuroshard;
namespace ens = neuroshard::ensemble;
namespace fs = std::filesystem;

namespace {

const fs::path kData = NEUROSHARD_SHARED_DATA;
const fs::path kNordland = kData / "nordland";
const fs::path kFilter = kNordland / "vprsnn_frame_filter.txt";

using neuroshard::test_support::message_of;
using neuroshard::test_support::ScratchFolder;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void write_file(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::vector<std::string> names_of(const ens::Traverse& traverse) {
  std::vector<std::string> names;
  for (const fs::path& file : traverse.files) names.push_back(file.filename().string());
  return names;
}

}  // namespace

TEST(Pattern, GlobStarAndQuestionMark) {
  EXPECT_TRUE(ens::matches_pattern("images-05000.png", "images-*.png"));
  EXPECT_TRUE(ens::matches_pattern("images-.png", "images-*.png"));
  EXPECT_FALSE(ens::matches_pattern("images-05000.jpg", "images-*.png"));
  EXPECT_FALSE(ens::matches_pattern("other-05000.png", "images-*.png"));
  EXPECT_TRUE(ens::matches_pattern("a.png.png", "*.png"));
  EXPECT_TRUE(ens::matches_pattern("abc", "a?c"));
  EXPECT_FALSE(ens::matches_pattern("abbc", "a?c"));
  EXPECT_TRUE(ens::matches_pattern("anything", "*"));
  EXPECT_TRUE(ens::matches_pattern("x-1-2-3.png", "*-*-3.png"));
  EXPECT_FALSE(ens::matches_pattern("", "?"));
}

TEST(PlaceOrder, NumbersFirstThenName) {
  EXPECT_TRUE(ens::place_order_less("images-9.png", "images-10.png"));
  EXPECT_FALSE(ens::place_order_less("images-10.png", "images-9.png"));
  EXPECT_TRUE(ens::place_order_less("images-00010.png", "images-00020.png"));
  EXPECT_TRUE(ens::place_order_less("cam1-frame2.png", "cam1-frame10.png"));
  EXPECT_TRUE(ens::place_order_less("cam1-frame10.png", "cam2-frame1.png"));
  EXPECT_TRUE(ens::place_order_less("a02.png", "a2.png"));  // same number: by name
  EXPECT_FALSE(ens::place_order_less("a2.png", "a2.png"));
  EXPECT_TRUE(ens::place_order_less("image.png", "image-0.png"));  // no number sorts first
  EXPECT_TRUE(ens::place_order_less("f99999999999999999999999.png", "f100000000000000000000000.png"));
}

TEST(TraverseFromFolder, MatchingFilesInFrameOrder) {
  ScratchFolder folder("traverse-order");
  const fs::path summer = folder.path() / "summer";
  fs::create_directories(summer / "images-7.png");  // a folder, not an image
  for (const char* name : {"images-100.png", "images-9.png", "images-10.png", "notes.txt", "images-3.jpg"}) {
    write_file(summer / name, "x");
  }
  const ens::Traverse traverse = ens::traverse_from_folder(summer, "images-*.png");
  EXPECT_EQ(traverse.name, "summer");
  EXPECT_EQ(traverse.source, summer);
  EXPECT_EQ(names_of(traverse), (std::vector<std::string>{"images-9.png", "images-10.png", "images-100.png"}));
  EXPECT_EQ(traverse.files.front(), summer / "images-9.png");
  EXPECT_EQ(ens::traverse_from_folder(summer / "", "*.png", "reference").name, "reference");
  EXPECT_EQ(ens::traverse_from_folder(summer / "").name, "summer");
  EXPECT_EQ(ens::traverse_from_folder(summer).size(), 5u);  // every regular file
}

TEST(TraverseFromFolder, RealNordlandSeason) {
  const ens::Traverse summer = ens::traverse_from_folder(kNordland / "summer", "images-*.png");
  ASSERT_EQ(summer.size(), 3576u);
  EXPECT_EQ(summer.files.front().filename(), "images-00010.png");
  EXPECT_EQ(summer.files[1].filename(), "images-00020.png");
  EXPECT_EQ(summer.files.back().filename(), "images-35760.png");
}

TEST(TraverseFromList, ResolvesRelativePathsAgainstTheListFolder) {
  ScratchFolder folder("traverse-list");
  fs::create_directories(folder.path() / "frames");
  fs::create_directories(folder.path() / "lists");
  write_file(folder.path() / "frames" / "b.png", "x");
  write_file(folder.path() / "frames" / "a.png", "x");
  const fs::path absolute = folder.path() / "frames" / "c.png";
  write_file(absolute, "x");
  const fs::path list = folder.path() / "lists" / "query.txt";
  write_file(list, "# query traverse\n\n  ../frames/b.png  \n" + absolute.string() + "\r\n../frames/a.png\n");
  const ens::Traverse traverse = ens::traverse_from_list(list);
  EXPECT_EQ(traverse.name, "query");
  EXPECT_EQ(traverse.source, list);
  ASSERT_EQ(traverse.size(), 3u);  // the order of the list, not sorted
  EXPECT_EQ(traverse.files[0], folder.path() / "lists" / "../frames/b.png");
  EXPECT_EQ(traverse.files[1], absolute);
  EXPECT_EQ(traverse.files[2].filename(), "a.png");
  EXPECT_TRUE(fs::exists(traverse.files[0]));
  EXPECT_EQ(ens::traverse_from_list(list, "winter").name, "winter");
}

TEST(FrameFilter, NordlandSummerAndWinterShare2761Places) {
  const ens::Traverse summer =
      ens::apply_frame_filter(ens::traverse_from_folder(kNordland / "summer", "images-*.png"), kFilter);
  const ens::Traverse winter =
      ens::apply_frame_filter(ens::traverse_from_folder(kNordland / "winter", "images-*.png"), kFilter);
  const std::vector<ens::Traverse> aligned = ens::common_places({summer, winter});
  ASSERT_EQ(aligned.size(), 2u);
  ASSERT_EQ(aligned[0].size(), 2761u);
  ASSERT_EQ(aligned[1].size(), 2761u);
  EXPECT_EQ(aligned[0].name, "summer");
  EXPECT_EQ(aligned[1].name, "winter");
  const std::vector<std::string> names = names_of(aligned[0]);
  EXPECT_EQ(names, names_of(aligned[1]));
  for (std::size_t i = 1; i < names.size(); ++i) EXPECT_TRUE(ens::place_order_less(names[i - 1], names[i])) << i;
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(aligned[0].files[i].parent_path().filename(), "summer");
    EXPECT_EQ(aligned[1].files[i].parent_path().filename(), "winter");
  }
  // The tunnel frame images-12000 is not a usable place.
  EXPECT_EQ(std::count(names.begin(), names.end(), "images-12000.png"), 0);
}

TEST(FrameFilter, KeepsListedFramesInFrameOrder) {
  ScratchFolder folder("traverse-filter");
  for (const char* name : {"f-30.png", "f-10.png", "f-20.png"}) write_file(folder.path() / name, "x");
  const ens::Traverse traverse = ens::traverse_from_folder(folder.path(), "f-*.png");
  const fs::path filter = folder.path() / "filter.txt";
  write_file(filter, "f-30.png\n# f-20.png\nf-10.png\nunrelated.png\n");
  EXPECT_EQ(names_of(ens::apply_frame_filter(traverse, filter)), (std::vector<std::string>{"f-10.png", "f-30.png"}));
  EXPECT_EQ(ens::read_name_list(filter), (std::vector<std::string>{"f-30.png", "f-10.png", "unrelated.png"}));
}

TEST(CommonPlaces, FollowsTheFirstTraverseOrder) {
  const ens::Traverse a{"a", "a", {"x/3.png", "x/1.png", "x/2.png", "x/4.png"}};
  const ens::Traverse b{"b", "b", {"y/1.png", "y/2.png", "y/3.png"}};
  const std::vector<ens::Traverse> common = ens::common_places({a, b});
  EXPECT_EQ(common[0].files, (std::vector<fs::path>{"x/3.png", "x/1.png", "x/2.png"}));
  EXPECT_EQ(common[1].files, (std::vector<fs::path>{"y/3.png", "y/1.png", "y/2.png"}));
  EXPECT_TRUE(ens::common_places({}).empty());
}

TEST(TraverseErrors, MissingFolderNamesIt) {
  const fs::path missing = kData / "no-such-season";
  const std::string message = message_of<ens::DataError>([&] { ens::traverse_from_folder(missing); });
  EXPECT_TRUE(contains(message, missing.string())) << message;
}

TEST(TraverseErrors, FolderWithoutMatchingImageNamesFolderAndPattern) {
  ScratchFolder folder("traverse-nomatch");
  write_file(folder.path() / "readme.txt", "x");
  const std::string message =
      message_of<ens::DataError>([&] { ens::traverse_from_folder(folder.path(), "images-*.png"); });
  EXPECT_TRUE(contains(message, folder.path().string())) << message;
  EXPECT_TRUE(contains(message, "images-*.png")) << message;
  const fs::path file = folder.path() / "readme.txt";
  EXPECT_TRUE(contains(message_of<ens::DataError>([&] { ens::traverse_from_folder(file); }), file.string()));
}

TEST(TraverseErrors, ListNamingMissingFileNamesListLineAndFile) {
  ScratchFolder folder("traverse-listmissing");
  write_file(folder.path() / "present.png", "x");
  const fs::path list = folder.path() / "reference.txt";
  write_file(list, "# header\npresent.png\nabsent.png\n");
  const std::string message = message_of<ens::DataError>([&] { ens::traverse_from_list(list); });
  EXPECT_TRUE(contains(message, list.string())) << message;
  EXPECT_TRUE(contains(message, "line 3")) << message;
  EXPECT_TRUE(contains(message, (folder.path() / "absent.png").string())) << message;

  const fs::path missing_list = folder.path() / "missing.txt";
  EXPECT_TRUE(contains(message_of<ens::DataError>([&] { ens::traverse_from_list(missing_list); }),
                       missing_list.string()));
  const fs::path empty_list = folder.path() / "empty.txt";
  write_file(empty_list, "# nothing\n\n");
  EXPECT_TRUE(contains(message_of<ens::DataError>([&] { ens::traverse_from_list(empty_list); }),
                       empty_list.string()));
}

TEST(TraverseErrors, EmptyPlaceSetAfterFilteringNamesTheFilter) {
  ScratchFolder folder("traverse-emptyfilter");
  const fs::path filter = folder.path() / "frame_filter.txt";
  write_file(filter, "images-99999.png\n");
  const ens::Traverse summer = ens::traverse_from_folder(kNordland / "summer", "images-*.png");
  const std::string message = message_of<ens::DataError>([&] { ens::apply_frame_filter(summer, filter); });
  EXPECT_TRUE(contains(message, filter.string())) << message;
  EXPECT_TRUE(contains(message, (kNordland / "summer").string())) << message;

  const fs::path missing = folder.path() / "no_filter.txt";
  EXPECT_TRUE(contains(message_of<ens::DataError>([&] { ens::apply_frame_filter(summer, missing); }),
                       missing.string()));
}

TEST(TraverseErrors, NoCommonPlaceOrDuplicateNameNamesTheTraverses) {
  const ens::Traverse a{"a", "folder-a", {"x/1.png"}};
  const ens::Traverse b{"b", "folder-b", {"y/2.png"}};
  const std::string disjoint = message_of<ens::DataError>([&] { ens::common_places({a, b}); });
  EXPECT_TRUE(contains(disjoint, "folder-a") && contains(disjoint, "folder-b")) << disjoint;
  const ens::Traverse twice{"c", "list-c.txt", {"x/1.png", "z/1.png"}};
  const std::string duplicate = message_of<ens::DataError>([&] { ens::common_places({twice, a}); });
  EXPECT_TRUE(contains(duplicate, "list-c.txt") && contains(duplicate, "1.png")) << duplicate;
}

TEST(LoadImages, ParallelLoadingEqualsOneByOne) {
  const ens::Traverse summer =
      ens::apply_frame_filter(ens::traverse_from_folder(kNordland / "summer", "images-*.png"), kFilter);
  const ens::Traverse block{summer.name, summer.source,
                            {summer.files.begin() + 500, summer.files.begin() + 540}};
  const std::vector<ens::PlaceImage> images = ens::load_images(block, {}, 2);
  ASSERT_EQ(images.size(), 40u);
  for (std::size_t i = 0; i < images.size(); ++i) EXPECT_EQ(images[i], ens::preprocess_image(block.files[i])) << i;
  EXPECT_EQ(ens::load_images(block, {}, 1), images);
  EXPECT_NE(images[0], images[1]);
}

TEST(LoadImages, MixedSizesNameTheFileAndBothSizes) {
  const fs::path nordland = kNordland / "summer" / "images-05000.png";
  const fs::path corridor = kData / "corridor" / "ref" / "0000000.jpg";
  const ens::Traverse mixed{"mixed", "mixed.txt", {nordland, nordland, corridor}};
  const std::string message = message_of<ens::DataError>([&] { ens::load_images(mixed, {}, 2); });
  EXPECT_TRUE(contains(message, corridor.string())) << message;
  EXPECT_TRUE(contains(message, nordland.string())) << message;
  EXPECT_TRUE(contains(message, "160x120")) << message;
  EXPECT_TRUE(contains(message, "64x32")) << message;
}

TEST(LoadImages, UnreadableFrameNamesIt) {
  ScratchFolder folder("traverse-badframe");
  const fs::path broken = folder.path() / "images-00020.png";
  write_file(broken, "truncated");
  const ens::Traverse traverse{"t", folder.path(), {kNordland / "summer" / "images-00010.png", broken}};
  const std::string message = message_of<ens::DataError>([&] { ens::load_images(traverse, {}, 2); });
  EXPECT_TRUE(contains(message, broken.string())) << message;
}

TEST(PlaceBlocks, ConsecutiveBlocksWithAShorterLastOne) {
  const std::vector<ens::PlaceBlock> test_block = ens::place_blocks(500, 2761);
  ASSERT_EQ(test_block.size(), 91u);  // nordland-sw test block: 90 x 25 + 11
  EXPECT_EQ(test_block.front(), (ens::PlaceBlock{500, 525}));
  EXPECT_EQ(test_block[1], (ens::PlaceBlock{525, 550}));
  EXPECT_EQ(test_block.back(), (ens::PlaceBlock{2750, 2761}));
  EXPECT_EQ(test_block.back().size(), 11u);
  EXPECT_EQ(ens::place_blocks(0, 500).size(), 20u);
  const std::vector<ens::PlaceBlock> corridor = ens::place_blocks(25, 111);
  EXPECT_EQ(corridor, (std::vector<ens::PlaceBlock>{{25, 50}, {50, 75}, {75, 100}, {100, 111}}));
  EXPECT_EQ(ens::place_blocks(0, 10, 4), (std::vector<ens::PlaceBlock>{{0, 4}, {4, 8}, {8, 10}}));
  EXPECT_TRUE(ens::place_blocks(7, 7).empty());
  EXPECT_THROW(ens::place_blocks(0, 10, 0), ns::ParameterError);
  EXPECT_THROW(ens::place_blocks(10, 0), ns::ParameterError);
}

// The data shipped in data/ for runs without arguments: places 500..699 of nordland-sw and the
// corridor set, copied unchanged.
TEST(EmbeddedData, NordlandMiniIsTheFirst200TestPlaces) {
  const fs::path mini = fs::path(NEUROSHARD_FIXTURES).parent_path().parent_path() / "data" / "nordland-mini";
  const fs::path frames = mini / "frames.txt";
  const std::vector<ens::Traverse> shipped =
      ens::common_places({ens::apply_frame_filter(ens::traverse_from_folder(mini / "summer", "images-*.png"), frames),
                          ens::apply_frame_filter(ens::traverse_from_folder(mini / "winter", "images-*.png"), frames)});
  ASSERT_EQ(shipped[0].size(), 200u);
  ASSERT_EQ(shipped[1].size(), 200u);
  EXPECT_EQ(names_of(shipped[0]), ens::read_name_list(frames));

  const std::vector<ens::Traverse> full = ens::common_places(
      {ens::apply_frame_filter(ens::traverse_from_folder(kNordland / "summer", "images-*.png"), kFilter),
       ens::apply_frame_filter(ens::traverse_from_folder(kNordland / "winter", "images-*.png"), kFilter)});
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(shipped[0].files[i].filename(), full[0].files[500 + i].filename()) << i;
  }
  const ens::Traverse first_two{"w", mini, {shipped[1].files[0], shipped[1].files[199]}};
  const ens::Traverse originals{"w", kNordland, {full[1].files[500], full[1].files[699]}};
  EXPECT_EQ(ens::load_images(first_two), ens::load_images(originals));
}

TEST(EmbeddedData, CorridorHas111AlignedPlaces) {
  const fs::path corridor = fs::path(NEUROSHARD_FIXTURES).parent_path().parent_path() / "data" / "corridor";
  const std::vector<ens::Traverse> aligned = ens::common_places(
      {ens::traverse_from_folder(corridor / "ref", "*.jpg"), ens::traverse_from_folder(corridor / "query", "*.jpg")});
  ASSERT_EQ(aligned[0].size(), 111u);
  EXPECT_EQ(aligned[0].files.front().filename(), "0000000.jpg");
  EXPECT_EQ(aligned[1].files.back().filename(), "0000110.jpg");
  EXPECT_TRUE(fs::exists(corridor / "LICENSE_VPR-Bench_MIT.txt"));
  EXPECT_EQ(ens::load_images(aligned[1]).size(), 111u);
}
