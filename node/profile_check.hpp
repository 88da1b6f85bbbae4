// Checks of a process's DDS set-up that Fast DDS would only report late or
// not at all, made before the participant is created so that a mistake ends
// the process at once with a configuration error (exit 2) naming it:
//
//  * ROS_DISCOVERY_SERVER set: Fast DDS would silently turn the participant
//    into a client of that discovery server, whatever the profile says, and
//    the run would wait for peers it can never meet (a 30 s start-up
//    timeout). Refused; deploy/profiles/discovery_server.xml is the way to use
//    a discovery server.
//  * a template placeholder left in the profile (@HOST_IP@ of multihost.xml).
//  * an interface whitelist none of whose addresses belongs to an interface
//    of this host: Fast DDS logs "All whitelist interfaces were filtered out"
//    and the process hears nobody. A whitelist with some addresses of this
//    host only warns about the others.
#pragma once

#include <string>
#include <vector>

namespace ugv {

/// The addresses (<address>) and interface names (<interface>) listed in
/// the <interfaceWhiteList> blocks of a profiles file's text.
std::vector<std::string> whitelistEntries(const std::string& profile_text);

/// The IPv4 and IPv6 addresses and the names of this host's interfaces
/// (getifaddrs), each as "name address".
std::vector<std::string> hostInterfaces();

/// Throws ConfigError (naming the file, or the variable, and what is wrong)
/// for any of the mistakes above in `profile_file`, an existing file.
void checkDdsSetup(const std::string& profile_file);

}  // namespace ugv
