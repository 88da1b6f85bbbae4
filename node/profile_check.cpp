#include "node/profile_check.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <regex>

#include "common/file_text.hpp"
#include "common/dds/participant.hpp"
#include "scenario/config_error.hpp"

namespace ugv {

namespace {

std::string addressText(const sockaddr* address) {
  char text[INET6_ADDRSTRLEN] = {};
  if (address->sa_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(address)->sin_addr, text, sizeof text);
  } else if (address->sa_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(address)->sin6_addr, text, sizeof text);
  }
  return text;
}

/// True when `entry` (an address or an interface name) names one of `interfaces`.
bool onThisHost(const std::string& entry, const std::vector<std::string>& interfaces) {
  return std::any_of(interfaces.begin(), interfaces.end(), [&](const std::string& interface) {
    const std::size_t space = interface.find(' ');
    return interface.compare(0, space, entry) == 0 || interface.compare(space + 1, std::string::npos, entry) == 0;
  });
}

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text.empty() ? "none" : text;
}

}  // namespace

std::vector<std::string> whitelistEntries(const std::string& profile_text) {
  std::vector<std::string> entries;
  const std::regex block(R"re(<interfaceWhiteList>([\s\S]*?)</interfaceWhiteList>)re");
  const std::regex entry(R"re(<(address|interface)>\s*([^<\s]+)\s*</(address|interface)>)re");
  for (auto b = std::sregex_iterator(profile_text.begin(), profile_text.end(), block); b != std::sregex_iterator();
       ++b) {
    const std::string inside = (*b)[1].str();
    for (auto e = std::sregex_iterator(inside.begin(), inside.end(), entry); e != std::sregex_iterator(); ++e) {
      entries.push_back((*e)[2].str());
    }
  }
  return entries;
}

std::vector<std::string> hostInterfaces() {
  std::vector<std::string> interfaces;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return interfaces;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr) continue;
    const std::string address = addressText(i->ifa_addr);
    if (!address.empty()) interfaces.push_back(std::string(i->ifa_name) + " " + address);
  }
  freeifaddrs(list);
  return interfaces;
}

void checkDdsSetup(const std::string& profile_file) {
  if (const char* server = std::getenv("ROS_DISCOVERY_SERVER"); server != nullptr && *server != '\0') {
    throw ConfigError("environment", "ROS_DISCOVERY_SERVER",
                      std::string("unset (it is '") + server +
                          "'): Fast DDS would make this process a client of that discovery server whatever the "
                          "profile says; use deploy/profiles/discovery_server.xml for a discovery server");
  }
  const std::string text = readFileText(profile_file).value_or("");
  if (const std::optional<std::string> placeholder = unfilledPlaceholder(text)) {
    throw ConfigError(profile_file, "--profile",
                      "a filled-in profile, but the template placeholder " + *placeholder +
                          " is still in it (see docs/profiles.md: sed -e 's/@HOST_IP@/<this host>/' ...)");
  }
  const std::vector<std::string> whitelist = whitelistEntries(text);
  if (whitelist.empty()) return;
  const std::vector<std::string> interfaces = hostInterfaces();
  std::vector<std::string> foreign;
  for (const std::string& entry : whitelist) {
    if (!onThisHost(entry, interfaces)) foreign.push_back(entry);
  }
  if (foreign.size() == whitelist.size()) {
    throw ConfigError(profile_file, "interfaceWhiteList",
                      "an address of this host, but " + joined(foreign) +
                          " is not on any of its interfaces (" + joined(interfaces) + ")");
  }
  for (const std::string& entry : foreign) {
    spdlog::warn("{}: whitelisted {} is not an address of this host; Fast DDS leaves it out", profile_file, entry);
  }
}

}  // namespace ugv
