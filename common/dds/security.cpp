#include "common/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>

namespace ugv {
namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

/// Thrown inside this file only: `file: problem`.
struct Problem {
  std::string line;
};

[[noreturn]] void fail(const std::string& file, const std::string& problem) { throw Problem{file + ": " + problem}; }

Bio openFile(const std::string& file) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) fail(file, "missing (no such file)");
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot be read");
  return bio;
}

std::string timeText(const ASN1_TIME* time) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), time);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

Cert readCertificate(const std::string& file) {
  Bio bio = openFile(file);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "not a PEM certificate");
  return cert;
}

/// A store holding `ca` only, checking times at `now`.
Store storeOf(const Cert& ca, std::time_t now) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

void checkCertificate(const std::string& file, const Cert& cert, const Cert& ca, const std::string& ca_file,
                      std::time_t now) {
  Store store = storeOf(ca, now);
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) == 1) return;
  const int error = X509_STORE_CTX_get_error(ctx.get());
  // The CA's own dates are checked first (checkSecurityFiles), so a date
  // error here is the certificate's.
  switch (error) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      fail(file, "certificate expired (not after " + timeText(X509_get0_notAfter(cert.get())) + ")");
    case X509_V_ERR_CERT_NOT_YET_VALID:
      fail(file, "certificate not valid yet (not before " + timeText(X509_get0_notBefore(cert.get())) + ")");
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
      fail(file, "certificate not signed by the identity CA " + ca_file);
    default:
      fail(file, std::string("certificate refused against ") + ca_file + ": " +
                     X509_verify_cert_error_string(error));
  }
}

void checkCaDates(const std::string& file, const Cert& ca, std::time_t now) {
  if (X509_cmp_time(X509_get0_notAfter(ca.get()), &now) < 0) {
    fail(file, "CA certificate expired (not after " + timeText(X509_get0_notAfter(ca.get())) + ")");
  }
  if (X509_cmp_time(X509_get0_notBefore(ca.get()), &now) > 0) {
    fail(file, "CA certificate not valid yet (not before " + timeText(X509_get0_notBefore(ca.get())) + ")");
  }
}

void checkKey(const std::string& file, const Cert& cert, const std::string& cert_file) {
  Bio bio = openFile(file);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) fail(file, "not a PEM private key (or one protected by a passphrase)");
  if (X509_check_private_key(cert.get(), key.get()) != 1) fail(file, "not the private key of " + cert_file);
}

/// The signed content of an S/MIME document, verified against `ca`.
std::string signedContent(const std::string& file, const Cert& ca, const std::string& ca_file, std::time_t now) {
  Bio bio = openFile(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  Bio content_owner(content);
  if (!p7) fail(file, "not an S/MIME signed document (unsigned, or not made by make_pki.sh)");
  Store store = storeOf(ca, now);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    fail(file, "signature does not verify against " + ca_file + " (tampered with, or signed by another CA)");
  }
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

std::string rfc2253Subject(const Cert& cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

/// `name` without the blanks around its commas (how Fast DDS compares them).
std::string compact(const std::string& name) { return std::regex_replace(name, std::regex(R"(\s*,\s*)"), ","); }

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  const auto last = text.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}

/// "YYYY-MM-DDTHH:MM:SS" (UTC) as a time_t; -1 if malformed.
std::time_t utcTime(const std::string& text) {
  std::tm tm{};
  if (sscanf(text.c_str(), "%d-%d-%dT%d:%d:%d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min,
             &tm.tm_sec) != 6) {
    return -1;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

void checkGrant(const std::string& file, const std::string& permissions, const Cert& cert, std::time_t now) {
  const std::string subject = rfc2253Subject(cert);
  static const std::regex grant_re(R"(<grant[^>]*>([\s\S]*?)</grant>)");
  static const std::regex subject_re(R"(<subject_name>([\s\S]*?)</subject_name>)");
  static const std::regex before_re(R"(<not_before>([^<]*)</not_before>)");
  static const std::regex after_re(R"(<not_after>([^<]*)</not_after>)");
  for (auto it = std::sregex_iterator(permissions.begin(), permissions.end(), grant_re); it != std::sregex_iterator();
       ++it) {
    const std::string grant = (*it)[1].str();
    std::smatch m;
    if (!std::regex_search(grant, m, subject_re) || compact(trimmed(m[1].str())) != compact(subject)) continue;
    std::smatch before;
    std::smatch after;
    if (!std::regex_search(grant, before, before_re) || !std::regex_search(grant, after, after_re)) {
      fail(file, "the grant of '" + subject + "' has no <validity>");
    }
    if (now < utcTime(trimmed(before[1].str()))) fail(file, "permissions not valid before " + before[1].str());
    if (now > utcTime(trimmed(after[1].str()))) fail(file, "permissions expired (not after " + after[1].str() + ")");
    return;
  }
  fail(file, "grants nothing to this certificate's subject '" + subject + "'");
}

}  // namespace

SecurityFiles securityFilesFor(const std::string& dir, const std::string& identity) {
  const std::filesystem::path root = std::filesystem::absolute(dir).lexically_normal();
  SecurityFiles files;
  files.identity_ca = (root / "ca.pem").string();
  files.permissions_ca = files.identity_ca;
  files.governance = (root / "governance.p7s").string();
  files.certificate = (root / identity / "cert.pem").string();
  files.private_key = (root / identity / "key.pem").string();
  files.permissions = (root / identity / "permissions.p7s").string();
  return files;
}

std::optional<std::string> checkSecurityFiles(const SecurityFiles& files, std::time_t now) {
  try {
    const Cert identity_ca = readCertificate(files.identity_ca);
    checkCaDates(files.identity_ca, identity_ca, now);
    const Cert cert = readCertificate(files.certificate);
    checkCertificate(files.certificate, cert, identity_ca, files.identity_ca, now);
    checkKey(files.private_key, cert, files.certificate);
    const Cert permissions_ca = readCertificate(files.permissions_ca);
    checkCaDates(files.permissions_ca, permissions_ca, now);
    signedContent(files.governance, permissions_ca, files.permissions_ca, now);
    checkGrant(files.permissions, signedContent(files.permissions, permissions_ca, files.permissions_ca, now), cert,
               now);
  } catch (const Problem& problem) {
    ERR_clear_error();
    return problem.line;
  }
  return std::nullopt;
}

}  // namespace ugv
