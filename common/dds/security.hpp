// DDS-Security material of one participant (builtin plugins of Fast DDS:
// PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC
// cryptography), as laid out by deploy/security/make_pki.sh:
//
//   DIR/ca.pem                      identity CA and permissions CA
//   DIR/governance.p7s              signed governance (S/MIME)
//   DIR/<identity>/cert.pem         this participant's certificate
//   DIR/<identity>/key.pem          its private key
//   DIR/<identity>/permissions.p7s  its signed permissions (S/MIME)
//
// checkSecurityFiles() proves with OpenSSL, before any participant exists,
// what Fast DDS would otherwise reject later and vaguely (or only when a peer
// tries to authenticate): every file there and readable, the certificate
// signed by the CA and valid now, the key the certificate's, governance and
// permissions signed by the CA and untouched since, the permissions naming
// this certificate's subject. Plain functions, no DDS.
#pragma once

#include <ctime>
#include <optional>
#include <string>

namespace ugv {

struct SecurityFiles {
  std::string identity_ca;   ///< PEM certificate of the CA that signs identities
  std::string certificate;   ///< PEM certificate of this participant
  std::string private_key;   ///< PEM private key of that certificate
  std::string permissions_ca;  ///< PEM certificate of the CA that signs governance and permissions
  std::string governance;    ///< S/MIME signed governance document
  std::string permissions;   ///< S/MIME signed permissions document
};

/// The files of `identity` ("sensor", "channel", "controller", "actuator",
/// "monitor") in a make_pki.sh folder; absolute paths (Fast DDS takes file:
/// URIs). Does not look at the files.
SecurityFiles securityFilesFor(const std::string& dir, const std::string& identity);

/// The first problem with `files` at time `now`, as one line naming the file
/// and what is wrong with it (e.g. "DIR/controller/cert.pem: certificate
/// expired (not after 2025-01-01 00:00:00 UTC)"); nullopt when Fast DDS will
/// accept them.
std::optional<std::string> checkSecurityFiles(const SecurityFiles& files, std::time_t now = std::time(nullptr));

}  // namespace ugv
