#include "herding_dds/security.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "herding_dds/credentials.hpp"
#include "herding_dds/participant.hpp"

namespace {
// Runs `script` with bash in `dir`; true when it exits 0.
bool run_in(const std::string& dir, const std::string& script) {
  const std::string file = dir + "/test_script.sh";
  std::ofstream(file) << "set -e\ncd '" << dir << "'\n" << script;
  return std::system(("bash '" + file + "' >'" + dir + "/test_script.log' 2>&1").c_str()) == 0;
}

// What creating a participant presenting `identity` of `dir` throws ("" when it joins).
std::string join_error(const std::string& dir, const std::string& identity) {
  try {
    herding_dds::Participant p(std::nullopt, herding_dds::SecurityFiles{dir, identity});
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}
}  // namespace

// Tests that a process told to be secured but without its credentials fails with an error
// naming the variable and the missing file, instead of joining the bus unsecured.
TEST(Security, MissingCredentialsAreAnErrorNamingTheFile) {
  ::setenv(herding_dds::kSecurityDirEnv, "/nonexistent/creds", 1);
  ::unsetenv(herding_dds::kIdentityEnv);
  try {
    herding_dds::Participant p;
    ADD_FAILURE() << "a participant was created without an identity";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("HERDING_DDS_IDENTITY is not"), std::string::npos)
        << e.what();
  }
  ::setenv(herding_dds::kIdentityEnv, "dog_1", 1);
  try {
    herding_dds::Participant p;
    ADD_FAILURE() << "a participant was created without credentials";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read /nonexistent/creds/ca.pem"),
              std::string::npos)
        << e.what();
  }
  ::unsetenv(herding_dds::kSecurityDirEnv);
  ::unsetenv(herding_dds::kIdentityEnv);
  EXPECT_NO_THROW(herding_dds::Participant());  // unset: the unsecured bus
}

// Tests that an identity past its validity is an error naming what expired and when, before
// Cyclone is handed it (whose own error says only that it refused the credentials): a
// certificate re-signed by the CA to have ended in 2020, then permissions whose not_after was
// 2020; the identity's own files, put back, join again.
TEST(Security, AnExpiredIdentityIsAnErrorNamingWhatExpiredAndWhen) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/herding-expiry-" +
                          std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  herding_dds::ensure_identities(dir, {"dog_1"}, {1});
  ASSERT_EQ(join_error(dir, "dog_1"), "");
  // openssl ca can backdate a certificate; the identity keeps its key and subject.
  ASSERT_TRUE(run_in(dir, R"(
cp dog_1/cert.pem cert.valid; cp dog_1/permissions.p7s permissions.valid
printf '[ca]\ndefault_ca=t\n[t]\ndatabase=old.txt\nnew_certs_dir=.\ndefault_md=sha256\npolicy=p\nserial=old.srl\n[p]\ncommonName=supplied\n' > old.cnf
: > old.txt; echo 1000 > old.srl
openssl req -new -key dog_1/key.pem -sha256 -subj /C=NL/O=herding/CN=dog_1 -out old.csr
openssl ca -batch -config old.cnf -keyfile ca.key -cert ca.pem -in old.csr -notext -preserveDN \
  -startdate 20200101000000Z -enddate 20200102000000Z -out dog_1/cert.pem
)")) << dir
     << "/test_script.log";
  std::string error = join_error(dir, "dog_1");
  EXPECT_NE(error.find("the certificate " + dir + "/dog_1/cert.pem expired on Jan  2 00:00:00 " +
                       "2020 GMT; peers refuse it (renew: tools/make-security " + dir + " --renew"),
            std::string::npos)
      << error;
  ASSERT_TRUE(run_in(dir, R"(
cp cert.valid dog_1/cert.pem
sed 's#<not_after>[^<]*</not_after>#<not_after>2020-01-02T00:00:00</not_after>#' \
  dog_1/permissions.xml > old.xml
openssl smime -sign -in old.xml -text -out dog_1/permissions.p7s -signer ca.pem -inkey ca.key
)")) << dir
     << "/test_script.log";
  error = join_error(dir, "dog_1");
  EXPECT_NE(error.find("the permissions " + dir +
                       "/dog_1/permissions.p7s expired on 2020-01-02T00:00:00 UTC"),
            std::string::npos)
      << error;
  ASSERT_TRUE(run_in(dir, "cp permissions.valid dog_1/permissions.p7s\n"));
  EXPECT_EQ(join_error(dir, "dog_1"), "");
  std::filesystem::remove_all(dir);
}
