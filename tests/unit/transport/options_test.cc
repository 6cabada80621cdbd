#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fdir/transport/participant.h"
#include "test_support.h"

namespace fdir::transport {
namespace {

TEST(ParseBackend, AcceptsBothNames) {
  EXPECT_EQ(ParseBackend("fast"), Backend::kFastDds);
  EXPECT_EQ(ParseBackend("cyclone"), Backend::kCyclone);
}

TEST(ParseBackend, RoundTripsBackendName) {
  for (Backend backend : {Backend::kFastDds, Backend::kCyclone}) {
    EXPECT_EQ(ParseBackend(BackendName(backend)), backend);
  }
}

TEST(ParseBackend, RejectsUnknownNamesNamingTheValue) {
  for (const std::string bad : {"xyz", "", "Fast", "cyclonedds", "fast "}) {
    try {
      ParseBackend(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("'" + bad + "'"), std::string::npos) << message;
      EXPECT_NE(message.find("expected fast or cyclone"), std::string::npos) << message;
    }
  }
}

// Issue 13: the DDS Security files of an identity, found in make_security's folder.
TEST(Naming, Ros2NamesAreWhatRmwExpects) {
  EXPECT_EQ(ParseNaming("plain"), Naming::kPlain);
  EXPECT_EQ(ParseNaming("ros2"), Naming::kRos2);
  EXPECT_EQ(WireTopicName(Naming::kPlain, "fdir_state_3"), "fdir_state_3");
  EXPECT_EQ(WireTopicName(Naming::kRos2, "fdir_state_3"), "rt/fdir_state_3");
  EXPECT_EQ(WireTypeName(Naming::kPlain, "fdir_msgs::VehicleState"), "fdir_msgs::VehicleState");
  EXPECT_EQ(WireTypeName(Naming::kRos2, "fdir_msgs::VehicleState"), "fdir_msgs::msg::dds_::VehicleState_");
  EXPECT_EQ(WireTypeName(Naming::kRos2, "fdir_msgs::FdirStatus"), "fdir_msgs::msg::dds_::FdirStatus_");
}

TEST(Naming, RefusalsNameTheValue) {
  for (const std::string bad : {"", "ROS2", "ros", "plain "}) {
    try {
      ParseNaming(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(WireTypeName(Naming::kRos2, "VehicleState"), std::invalid_argument);
  EXPECT_THROW(WireTypeName(Naming::kRos2, "::VehicleState"), std::invalid_argument);
}

TEST(VendorLog, ParsesTheFourLevelsAndNamesABadOne) {
  EXPECT_EQ(ParseVendorLog("off"), VendorLog::kOff);
  EXPECT_EQ(ParseVendorLog("error"), VendorLog::kError);
  EXPECT_EQ(ParseVendorLog("warning"), VendorLog::kWarning);
  EXPECT_EQ(ParseVendorLog("info"), VendorLog::kInfo);
  try {
    ParseVendorLog("loud");
    ADD_FAILURE() << "accepted 'loud'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'loud'"), std::string::npos) << e.what();
  }
}

TEST(SecurityFiles, FindsAnIdentitysFilesAndNamesWhatIsMissing) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "security_files_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* f : {"ca.pem", "governance.p7s", "permissions.p7s", "plant.pem", "plant.key"}) std::ofstream(dir / f) << "x";
  const SecurityOptions s = SecurityFiles(dir.string(), "plant");
  EXPECT_TRUE(s.enabled());
  EXPECT_EQ(s.identity_certificate, (dir / "plant.pem").string());
  EXPECT_EQ(s.private_key, (dir / "plant.key").string());
  EXPECT_EQ(s.identity_ca, (dir / "ca.pem").string());
  EXPECT_EQ(s.permissions_ca, s.identity_ca);
  EXPECT_EQ(s.governance, (dir / "governance.p7s").string());
  EXPECT_EQ(s.permissions, (dir / "permissions.p7s").string());
  try {
    SecurityFiles(dir.string(), "vehicle_3");
    ADD_FAILURE() << "accepted an identity without files";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle_3.pem"), std::string::npos) << e.what();
  }
  for (const std::string bad : {"", "../plant", "Plant", "plant/x", "a b"})
    EXPECT_THROW(SecurityFiles(dir.string(), bad), std::invalid_argument) << bad;
  EXPECT_FALSE(SecurityOptions{}.enabled());
  std::filesystem::remove_all(dir);
}

TEST(CreateParticipant, RejectsDomainOutOfRange) {
  for (Backend backend : {Backend::kFastDds, Backend::kCyclone}) {
    for (int domain : {-1, 233, 1000}) {
      ParticipantOptions options;
      options.backend = backend;
      options.domain_id = domain;
      EXPECT_THROW(CreateParticipant(options), std::invalid_argument)
          << BackendName(backend) << " domain " << domain;
    }
  }
}

TEST(CreateParticipant, RejectsMalformedAddresses) {
  for (Backend backend : {Backend::kFastDds, Backend::kCyclone}) {
    ParticipantOptions options;
    options.backend = backend;
    options.domain_id = 199;  // never reached: the options fail first
    options.network.peers = {"127.0.0.1", "not an <address>"};
    EXPECT_THROW(CreateParticipant(options), std::invalid_argument) << BackendName(backend);
  }
}

// Host names mean the same on both backends (Fast DDS itself takes IPv4 only).
TEST(CreateParticipant, ResolvesHostNames) {
  for (Backend backend : {Backend::kFastDds, Backend::kCyclone}) {
    ParticipantOptions options;
    options.backend = backend;
    options.domain_id = testing::domains::kHostNamePeers + testing::BackendIndex(backend);
    options.network.interface_address = "localhost";
    options.network.peers = {"localhost"};
    EXPECT_NO_THROW(CreateParticipant(options)) << BackendName(backend);
  }
}

}  // namespace
}  // namespace fdir::transport
