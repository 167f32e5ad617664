#include <boost/asio/ip/address.hpp>
#include <boost/system/error_code.hpp>

#include "text/number.h"
#include "transport/transport.h"

namespace vireo::transport {

base::Result<Endpoint, std::string> parse_endpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return "address '" + text + "': expected HOST:PORT";
  }
  std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  const auto port = vireo::text::parse_int(port_text, 0, 65535);
  if (!port) return "address '" + text + "': port '" + port_text + "' is not a number 0..65535";
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  boost::system::error_code error;
  const auto addr = boost::asio::ip::make_address(host, error);
  if (!error) return Endpoint(addr, static_cast<unsigned short>(*port));
  boost::asio::io_context io;
  boost::asio::ip::udp::resolver resolver(io);
  const auto results = resolver.resolve(boost::asio::ip::udp::v4(), host, port_text, error);
  if (error || results.empty()) return "address '" + text + "': cannot resolve '" + host + "'";
  return results.begin()->endpoint();
}

}  // namespace vireo::transport
