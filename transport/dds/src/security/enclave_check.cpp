// Checks an enclave the way DDS Security will, before Cyclone does, so that each problem gets one
// line naming the file and the fix (Cyclone refuses the participant with a generic error).
#include <fmt/format.h>
#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>
#include <quadmpc/dds/security.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "xml_scan.hpp"

namespace quadmpc::dds {
namespace {

namespace fs = std::filesystem;
using security::xmlElementText;
using security::xmlProblem;

struct OpensslDeleter {
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, OpensslDeleter>;

class Checker {
 public:
  Checker(const SecuritySettings& s, long long now)
      : settings_(s), files_(enclaveFiles(s.keystore, s.enclave)), now_(static_cast<time_t>(now)) {
    renew_ = fmt::format("quadmpc-keys enclave {} {} --role ROLE", s.keystore, s.enclave);
  }

  std::vector<std::string> run() {
    if (!locate()) return problems_;
    const auto identity_ca = certificate(files_.identity_ca, "identity CA");
    const auto permissions_ca = certificate(files_.permissions_ca, "permissions CA");
    const auto cert = certificate(files_.certificate, "identity certificate");
    if (cert && identity_ca) checkIssuedBy(cert.get(), identity_ca.get());
    if (cert) checkKey(cert.get());
    if (permissions_ca) {
      if (auto governance = signedDocument(files_.governance, permissions_ca.get()))
        governance_ = std::move(*governance);
      const auto permissions = signedDocument(files_.permissions, permissions_ca.get());
      if (permissions) checkPermissions(*permissions, cert.get());
    }
    return problems_;
  }
  const std::string& governance() const { return governance_; }

 private:
  template <class... Args>
  void problem(fmt::format_string<Args...> format, Args&&... args) {
    problems_.push_back(fmt::format(format, std::forward<Args>(args)...));
  }

  bool locate() {
    std::error_code ec;
    if (settings_.keystore.empty()) {
      problem("security ({}): no keystore given (security.keystore, or ROS_SECURITY_KEYSTORE)",
              settings_.source);
      return false;
    }
    if (!fs::is_directory(settings_.keystore, ec)) {
      problem("security: keystore {} does not exist (create it: quadmpc-keys create {})",
              settings_.keystore, settings_.keystore);
      return false;
    }
    if (!fs::is_directory(files_.directory, ec)) {
      problem("security: enclave {} is not in keystore {} (add it: {})", settings_.enclave,
              settings_.keystore, renew_);
      return false;
    }
    for (const auto* f : {&files_.identity_ca, &files_.certificate, &files_.private_key,
                          &files_.permissions_ca, &files_.governance, &files_.permissions}) {
      std::ifstream in(*f);
      if (!in) problem("{}: missing or unreadable (recreate the enclave: {})", *f, renew_);
    }
    return problems_.empty();
  }

  Owned<BIO> open(const std::string& path) { return Owned<BIO>(BIO_new_file(path.c_str(), "r")); }

  Owned<X509> certificate(const std::string& path, const char* what) {
    auto bio = open(path);
    Owned<X509> cert(bio ? PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!cert) {
      problem("{}: not a PEM certificate ({}; recreate the enclave: {})", path, what, renew_);
      return cert;
    }
    time_t now = now_;
    if (X509_cmp_time(X509_get0_notBefore(cert.get()), &now) > 0)
      problem("{}: the {} is not valid yet (check the clock; valid from {})", path, what,
              asn1Time(X509_get0_notBefore(cert.get())));
    if (X509_cmp_time(X509_get0_notAfter(cert.get()), &now) < 0)
      problem("{}: the {} expired on {} (renew it: {})", path, what,
              asn1Time(X509_get0_notAfter(cert.get())), renew_);
    return cert;
  }

  static std::string asn1Time(const ASN1_TIME* t) {
    Owned<BIO> out(BIO_new(BIO_s_mem()));
    ASN1_TIME_print(out.get(), t);
    char* data = nullptr;
    const long n = BIO_get_mem_data(out.get(), &data);
    return std::string(data, static_cast<std::size_t>(n));
  }

  void checkIssuedBy(X509* cert, X509* ca) {
    if (X509_check_issued(ca, cert) != X509_V_OK || X509_verify(cert, X509_get0_pubkey(ca)) != 1)
      problem(
          "{}: not issued by this keystore's identity CA {} (a certificate from another keystore? "
          "recreate the enclave: {})",
          files_.certificate, files_.identity_ca, renew_);
  }

  void checkKey(X509* cert) {
    auto bio = open(files_.private_key);
    Owned<EVP_PKEY> key(bio ? PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr)
                            : nullptr);
    if (!key) {
      problem("{}: not a PEM private key (recreate the enclave: {})", files_.private_key, renew_);
    } else if (X509_check_private_key(cert, key.get()) != 1) {
      problem("{}: does not belong to {} (the files come from different enclaves: {})",
              files_.private_key, files_.certificate, renew_);
    }
  }

  // The verified text of an S/MIME document signed by `ca`, or nothing (with the problem noted).
  std::optional<std::string> signedDocument(const std::string& path, X509* ca) {
    auto bio = open(path);
    BIO* content_raw = nullptr;
    Owned<PKCS7> p7(bio ? SMIME_read_PKCS7(bio.get(), &content_raw) : nullptr);
    Owned<BIO> content(content_raw);
    if (!p7) {
      problem("{}: not an S/MIME signed document (sign it with the permissions CA: {})", path,
              renew_);
      return std::nullopt;
    }
    Owned<X509_STORE> store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), ca);
    // The CA's key usage is DDS Security's business (Cyclone checks it); here only the signature.
    X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
    X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now_);
    Owned<BIO> out(BIO_new(BIO_s_mem()));
    if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
      problem(
          "{}: its signature does not verify with the permissions CA {} (signed by another "
          "keystore, or edited after signing: {})",
          path, files_.permissions_ca, renew_);
      return std::nullopt;
    }
    char* data = nullptr;
    const long n = BIO_get_mem_data(out.get(), &data);
    std::string text(data, static_cast<std::size_t>(n));
    if (const auto bad = xmlProblem(text); !bad.empty()) {
      problem("{}: malformed XML: {} (rewrite and re-sign it: {})", path, bad, renew_);
      return std::nullopt;
    }
    return text;
  }

  void checkPermissions(const std::string& xml, X509* cert) {
    const auto subject = xmlElementText(xml, "subject_name");
    const auto not_before = xmlElementText(xml, "not_before");
    const auto not_after = xmlElementText(xml, "not_after");
    if (!subject || !not_before || !not_after) {
      problem("{}: no grant with subject_name, not_before and not_after ({})", files_.permissions,
              renew_);
      return;
    }
    const auto from = parseUtc(*not_before), until = parseUtc(*not_after);
    if (!from || !until) {
      problem("{}: validity {} .. {} is not in YYYY-MM-DDTHH:MM:SS form", files_.permissions,
              *not_before, *not_after);
    } else if (now_ < *from) {
      problem("{}: the permissions are not valid before {} UTC (check the clock)",
              files_.permissions, *not_before);
    } else if (now_ > *until) {
      problem("{}: the permissions expired at {} UTC (renew them: {} --days N)", files_.permissions,
              *not_after, renew_);
    }
    if (cert != nullptr && rdnSet(*subject) != rdnSet(subjectOf(cert)))
      problem(
          "{}: grants {} but {} is {} (a certificate for another enclave; recreate the enclave: "
          "{})",
          files_.permissions, *subject, files_.certificate, subjectOf(cert), renew_);
  }

  static std::string subjectOf(X509* cert) {
    Owned<BIO> out(BIO_new(BIO_s_mem()));
    X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
    char* data = nullptr;
    const long n = BIO_get_mem_data(out.get(), &data);
    return std::string(data, static_cast<std::size_t>(n));
  }

  // "CN=/robot, O=x" as a set of trimmed key=value parts, so order and spacing do not matter.
  static std::set<std::string> rdnSet(const std::string& name) {
    std::set<std::string> parts;
    std::stringstream in(name);
    std::string part;
    while (std::getline(in, part, ',')) {
      std::string clean;
      for (char c : part)
        if (c != ' ') clean += c;
      if (!clean.empty()) parts.insert(clean);
    }
    return parts;
  }

  // DDS Security's dateTime: YYYY-MM-DDTHH:MM:SS, optionally with a fraction and Z or +-HH:MM.
  static std::optional<time_t> parseUtc(const std::string& text) {
    std::tm tm{};
    int consumed = 0;
    if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                    &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &consumed) != 6)
      return std::nullopt;
    tm.tm_year -= 1900;
    tm.tm_mon -= 1;
    time_t t = timegm(&tm);
    std::string rest = text.substr(static_cast<std::size_t>(consumed));
    if (!rest.empty() && rest.front() == '.') {
      const auto digits = rest.find_first_not_of("0123456789", 1);
      rest = digits == std::string::npos ? "" : rest.substr(digits);
    }
    int hours = 0, minutes = 0;
    char sign = 0;
    if (rest.empty() || rest == "Z") return t;
    if (std::sscanf(rest.c_str(), "%c%2d:%2d", &sign, &hours, &minutes) == 3 &&
        (sign == '+' || sign == '-'))
      return t - (sign == '+' ? 1 : -1) * (hours * 3600 + minutes * 60);
    return std::nullopt;
  }

  const SecuritySettings& settings_;
  EnclaveFiles files_;
  time_t now_;
  std::string renew_;
  std::vector<std::string> problems_;
  std::string governance_;
};

}  // namespace

std::vector<std::string> checkEnclave(const SecuritySettings& settings, long long now,
                                      std::string* governance_xml) {
  Checker checker(settings, now);
  auto problems = checker.run();
  if (governance_xml != nullptr) *governance_xml = checker.governance();
  return problems;
}

}  // namespace quadmpc::dds
