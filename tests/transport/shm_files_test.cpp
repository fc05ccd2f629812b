// transport::RemoveAbandonedShm on a directory laid out as Fast DDS lays out /dev/shm: a group is
// removed only when it is the mission's (new since the mission started, or a port of its domain),
// none of its locks is held and no process has any of its files open or mapped.
#include "transport/shm_files.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace ipas::transport {
namespace {

namespace fs = std::filesystem;

class Dir {
 public:
  Dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (fs::temp_directory_path() /
             ("ipas_shm_" + std::string(info->name()) + "_" + std::to_string(getpid())))
                .string();
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Dir() { fs::remove_all(path_); }
  std::string Make(const std::string& name) const {
    std::ofstream(path_ + "/" + name) << std::string(4096, '\0');
    return path_ + "/" + name;
  }
  bool Has(const std::string& name) const { return fs::exists(path_ + "/" + name); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(ShmFiles, NamesAndGroups) {
  EXPECT_EQ(ShmGroup("sem.fastrtps_port7411_mutex"), "fastrtps_port7411");
  EXPECT_EQ(ShmGroup("fastrtps_port7411_el"), "fastrtps_port7411");
  EXPECT_EQ(ShmGroup("fastrtps_port7411_sl"), "fastrtps_port7411");
  EXPECT_EQ(ShmGroup("fastrtps_1b2f6a7052b84686_el"), "fastrtps_1b2f6a7052b84686");
  EXPECT_EQ(ShmGroup("fastrtps_1b2f6a7052b84686"), "fastrtps_1b2f6a7052b84686");
  // Domain 128: RTPS ports 39400 .. 39649.
  EXPECT_TRUE(IsDomainPort("fastrtps_port39400", 128));
  EXPECT_TRUE(IsDomainPort("fastrtps_port39649", 128));
  EXPECT_FALSE(IsDomainPort("fastrtps_port39650", 128));
  EXPECT_FALSE(IsDomainPort("fastrtps_port39399", 128));
  EXPECT_FALSE(IsDomainPort("fastrtps_1b2f6a7052b84686", 128));
  Dir d;
  d.Make("fastrtps_port7400");
  d.Make("sem.fastrtps_port7400_mutex");
  d.Make("fast_datasharing_01.0f_x");
  d.Make("something_else");
  d.Make("sem.other");
  EXPECT_EQ(ShmEntries(d.path()),
            (std::set<std::string>{"fast_datasharing_01.0f_x", "fastrtps_port7400",
                                   "sem.fastrtps_port7400_mutex"}));
}

TEST(ShmFiles, OnlyTheMissionsAbandonedGroupsAreRemoved) {
  Dir d;
  // Before the mission: an old dead segment and an old port of another domain (not ours).
  d.Make("fastrtps_00000000000000aa");
  d.Make("fastrtps_00000000000000aa_el");
  d.Make("fastrtps_port7411");
  d.Make("fastrtps_port39414");  // domain 128's, from an earlier mission on it
  const std::set<std::string> before = ShmEntries(d.path());
  // The mission (domain 128): a dead process's segment and port; a live process's segment (its
  // lock held); a port some process still maps.
  d.Make("fastrtps_00000000000000bb");
  d.Make("fastrtps_00000000000000bb_el");
  d.Make("fastrtps_port39412");
  d.Make("fastrtps_port39412_el");
  d.Make("sem.fastrtps_port39412_mutex");
  d.Make("fastrtps_00000000000000cc");
  const std::string lock = d.Make("fastrtps_00000000000000cc_el");
  const std::string mapped = d.Make("fastrtps_port39413");
  d.Make("sem.fastrtps_port39413_mutex");
  const int lfd = open(lock.c_str(), O_RDONLY);
  ASSERT_GE(lfd, 0);
  ASSERT_EQ(flock(lfd, LOCK_EX | LOCK_NB), 0);
  const int mfd = open(mapped.c_str(), O_RDWR);
  ASSERT_GE(mfd, 0);
  void* m = mmap(nullptr, 4096, PROT_READ, MAP_SHARED, mfd, 0);
  ASSERT_NE(m, MAP_FAILED);
  close(mfd);  // mapped only
  const ShmSweep s = RemoveAbandonedShm(before, 128, d.path());
  for (const char* gone : {"fastrtps_00000000000000bb", "fastrtps_00000000000000bb_el",
                           "fastrtps_port39412", "fastrtps_port39412_el",
                           "sem.fastrtps_port39412_mutex", "fastrtps_port39414"}) {
    EXPECT_FALSE(d.Has(gone)) << gone;
    EXPECT_TRUE(Contains(s.removed, gone)) << gone;
  }
  EXPECT_EQ(s.removed.size(), 6u);
  for (const char* kept : {"fastrtps_00000000000000aa", "fastrtps_00000000000000aa_el",
                           "fastrtps_port7411", "fastrtps_00000000000000cc",
                           "fastrtps_00000000000000cc_el", "fastrtps_port39413",
                           "sem.fastrtps_port39413_mutex"})
    EXPECT_TRUE(d.Has(kept)) << kept;
  EXPECT_TRUE(Contains(s.in_use, "fastrtps_00000000000000cc"));
  EXPECT_TRUE(Contains(s.in_use, "fastrtps_port39413"));
  // Once the lock is let go and the mapping gone, they are abandoned too.
  munmap(m, 4096);
  close(lfd);
  const ShmSweep again = RemoveAbandonedShm(before, 128, d.path());
  EXPECT_EQ(again.removed.size(), 4u);
  EXPECT_FALSE(d.Has("fastrtps_port39413"));
  EXPECT_FALSE(d.Has("fastrtps_00000000000000cc_el"));
  EXPECT_TRUE(d.Has("fastrtps_00000000000000aa"));  // never the mission's
}

}  // namespace
}  // namespace ipas::transport
