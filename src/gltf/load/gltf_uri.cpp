// URIs of buffers and images: data: URIs (strict base64) and relative
// references resolved inside the asset's folder, with our own file
// access (tinygltf is never given a path: gltf_tinygltf.cpp).
//
// A relative reference is percent-decoded once (RFC 3986; "+" stays
// "+", unlike tinygltf's dlib::urldecode, and a broken escape is refused
// rather than turned into a NUL byte), split into segments, "." dropped
// and ".." applied lexically: one that would climb above the folder is
// refused, whether written as ".." or "%2e%2e".  An encoded "/" or NUL,
// a backslash, a query or fragment, a scheme other than data:, an
// authority ("//host") or an absolute path are refused.  The path is
// then resolved with realpath(3) and must stay inside the folder's own
// realpath, so a symbolic link that leads outside is refused too; the
// file is opened with openat2(RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS) on
// that resolved path (no symbolic link left to swap in between), or
// O_NOFOLLOW where the kernel lacks openat2, and must be a regular file.
// Messages never give the size of a file outside the folder: such a file
// is never opened.
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <linux/openat2.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "gltf_internal.hpp"

namespace qrg {

namespace {

bool
is_alpha(unsigned char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

bool
is_digit(unsigned char c)
{
	return c >= '0' && c <= '9';
}

int
hex_value(unsigned char c)
{
	if (is_digit(c))
		return c - '0';
	if (c >= 'a' && c <= 'f')
		return c - 'a' + 10;
	if (c >= 'A' && c <= 'F')
		return c - 'A' + 10;
	return -1;
}

// The value of a base64 digit, or -1.
int
b64_value(unsigned char c)
{
	if (c >= 'A' && c <= 'Z')
		return c - 'A';
	if (c >= 'a' && c <= 'z')
		return c - 'a' + 26;
	if (is_digit(c))
		return c - '0' + 52;
	if (c == '+')
		return 62;
	if (c == '/')
		return 63;
	return -1;
}

bool
parse_data(const std::string &uri, UriRef *out, std::string *why)
{
	size_t comma = uri.find(',');
	if (comma == std::string::npos) {
		*why = "data: URI without ','";
		return false;
	}
	std::string header = uri.substr(5, comma - 5);
	const std::string b64 = ";base64";
	out->kind = UriRef::DATA;
	if (header.size() >= b64.size() &&
	    header.compare(header.size() - b64.size(), b64.size(), b64) == 0) {
		out->base64 = true;
		header.resize(header.size() - b64.size());
	}
	out->mime = header;
	out->payload = comma + 1;
	return true;
}

} // namespace

bool
uri_parse(const std::string &uri, UriRef *out, std::string *why)
{
	*out = UriRef();
	if (uri.empty()) {
		*why = "empty URI";
		return false;
	}

	// A scheme is ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":".
	size_t stop = uri.find_first_of(":/?#");
	if (stop != std::string::npos && uri[stop] == ':') {
		bool scheme = stop > 0 && is_alpha((unsigned char)uri[0]);
		for (size_t i = 1; scheme && i < stop; i++) {
			unsigned char c = (unsigned char)uri[i];
			scheme = is_alpha(c) || is_digit(c) || c == '+' ||
			    c == '-' || c == '.';
		}
		if (!scheme) {
			*why = "not a valid URI (a ':' in its first segment)";
			return false;
		}
		std::string name = uri.substr(0, stop);
		for (char &c : name)
			if (c >= 'A' && c <= 'Z')
				c = (char)(c - 'A' + 'a');
		if (name == "data")
			return parse_data(uri, out, why);
		*why = "scheme \"" + name + ":\" not supported (only data: "
		    "and paths relative to the asset)";
		return false;
	}
	if (uri[0] == '/') {
		*why = uri.size() > 1 && uri[1] == '/' ?
		    "network-path reference (\"//host\") not supported" :
		    "absolute path not allowed (only paths relative to the "
		    "asset)";
		return false;
	}

	std::vector<std::string> segments;
	std::string seg;
	for (size_t i = 0; i <= uri.size(); i++) {
		unsigned char c = i < uri.size() ? (unsigned char)uri[i] : '/';

		if (c == '/') {
			if (seg == "..") {
				if (segments.empty()) {
					*why = "path leads out of the asset's "
					    "folder (\"..\")";
					return false;
				}
				segments.pop_back();
			} else if (!seg.empty() && seg != ".") {
				segments.push_back(seg);
			}
			seg.clear();
			continue;
		}
		if (c == '?' || c == '#') {
			*why = "query or fragment in a file URI";
			return false;
		}
		if (c == '\\') {
			*why = "backslash in a URI (use '/')";
			return false;
		}
		if (c < 0x20 || c == 0x7f) {
			*why = "control character in a URI";
			return false;
		}
		if (c == '%') {
			int hi = -1, lo = -1;
			if (i + 2 < uri.size()) {
				hi = hex_value((unsigned char)uri[i + 1]);
				lo = hex_value((unsigned char)uri[i + 2]);
			}
			if (hi < 0 || lo < 0) {
				*why = "malformed percent-escape";
				return false;
			}
			unsigned char v = (unsigned char)(hi * 16 + lo);
			if (v == 0) {
				*why = "encoded NUL byte (%00) in a URI";
				return false;
			}
			if (v == '/' || v == '\\') {
				*why = "encoded path separator (%2F or %5C) in "
				    "a URI";
				return false;
			}
			seg.push_back((char)v);
			i += 2;
			continue;
		}
		seg.push_back((char)c);
	}
	if (segments.empty()) {
		*why = "URI names the asset's folder, not a file";
		return false;
	}
	out->kind = UriRef::RELATIVE;
	for (size_t i = 0; i < segments.size(); i++) {
		if (i > 0)
			out->path += '/';
		out->path += segments[i];
	}
	return true;
}

bool
base64_length(const char *s, size_t n, uint64_t *len, std::string *why)
{
	if (n % 4 != 0) {
		*why = "base64 data whose length is not a multiple of 4";
		return false;
	}
	size_t pad = 0;
	if (n > 0 && s[n - 1] == '=')
		pad = (n > 1 && s[n - 2] == '=') ? 2 : 1;
	for (size_t i = 0; i < n - pad; i++)
		if (b64_value((unsigned char)s[i]) < 0) {
			*why = "invalid base64 character at position " +
			    std::to_string(i);
			return false;
		}
	if (pad > 0) {
		// The bits the padding leaves over must be zero (RFC 4648
		// section 3.5), so that each text decodes one way only.
		int last = b64_value((unsigned char)s[n - pad - 1]);
		if ((pad == 1 && (last & 0x3) != 0) ||
		    (pad == 2 && (last & 0xf) != 0)) {
			*why = "base64 data with non-zero padding bits";
			return false;
		}
	}
	*len = (uint64_t)(n / 4) * 3 - pad;
	return true;
}

void
base64_decode(const char *s, size_t n, std::vector<unsigned char> *out)
{
	out->reserve(out->size() + n / 4 * 3);
	for (size_t i = 0; i + 4 <= n; i += 4) {
		int v[4];
		int k = 0;
		for (; k < 4 && s[i + k] != '='; k++)
			v[k] = b64_value((unsigned char)s[i + k]);
		uint32_t w = 0;
		for (int j = 0; j < 4; j++)
			w = w << 6 | (uint32_t)(j < k ? v[j] : 0);
		out->push_back((unsigned char)(w >> 16));
		if (k > 2)
			out->push_back((unsigned char)(w >> 8));
		if (k > 3)
			out->push_back((unsigned char)w);
	}
}

Resolver::~Resolver()
{
	if (dirfd_ >= 0)
		close(dirfd_);
}

bool
Resolver::open(const char *dir, std::string *why)
{
	if (dir == nullptr)
		return true;
	char *real = realpath(dir, nullptr);
	if (real == nullptr) {
		*why = no_dir_ = std::string("asset folder \"") + dir + "\": " +
		    strerror(errno);
		return false;
	}
	root_ = real;
	free(real);
	dirfd_ = ::open(root_.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
	if (dirfd_ < 0) {
		*why = no_dir_ = std::string("asset folder \"") + dir + "\": " +
		    strerror(errno);
		return false;
	}
	return true;
}

qr_status
Resolver::locate(const std::string &rel, std::string *real,
    std::string *why, bool *missing) const
{
	if (missing != nullptr)
		*missing = false;
	if (dirfd_ < 0) {
		*why = !no_dir_.empty() ? no_dir_ : "external file, but the "
		    "asset has no folder (read from standard input): embed it "
		    "or read the asset from a file";
		return QR_ERR_PARSE;
	}
	std::string full = root_ + "/" + rel;
	char *r = realpath(full.c_str(), nullptr);
	if (r == nullptr) {
		int e = errno;
		if (e == ELOOP) {
			*why = "too many symbolic links";
			return QR_ERR_PARSE;
		}
		*why = strerror(e);
		// A file the asset names but that is not there: the asset
		// is incomplete (malformed), not unreadable.
		if (e != ENOENT && e != ENOTDIR)
			return QR_ERR_IO;
		if (missing != nullptr)
			*missing = true;
		return QR_ERR_PARSE;
	}
	*real = r;
	free(r);
	std::string prefix = root_ == "/" ? root_ : root_ + "/";
	if (real->size() <= prefix.size() ||
	    real->compare(0, prefix.size(), prefix) != 0) {
		real->clear();
		*why = "resolves (through a symbolic link) outside the asset's "
		    "folder";
		return QR_ERR_PARSE;
	}
	return QR_OK;
}

qr_status
Resolver::read(const std::string &rel, uint64_t min_size, uint64_t max_size,
    std::vector<unsigned char> *out, std::string *real,
    std::string *why) const
{
	qr_status st = locate(rel, real, why);
	if (st != QR_OK)
		return st;

	std::string prefix = root_ == "/" ? root_ : root_ + "/";
	std::string inside = real->substr(prefix.size());
	int flags = O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY;
	struct open_how how;
	std::memset(&how, 0, sizeof(how));
	how.flags = (uint64_t)flags;
	how.resolve = RESOLVE_BENEATH | RESOLVE_NO_SYMLINKS |
	    RESOLVE_NO_MAGICLINKS;
	int fd = (int)syscall(SYS_openat2, dirfd_, inside.c_str(), &how,
	    sizeof(how));
	if (fd < 0 && (errno == ENOSYS || errno == EPERM)) {
		// No openat2 (kernel before 5.6, or a seccomp filter).
		fd = openat(dirfd_, inside.c_str(), flags | O_NOFOLLOW);
	}
	if (fd < 0) {
		int e = errno;
		if (e == EXDEV || e == ELOOP) {
			*why = "path changed while being opened (symbolic link)";
			return QR_ERR_PARSE;
		}
		*why = strerror(e);
		return QR_ERR_IO;
	}

	struct stat sb;
	if (fstat(fd, &sb) != 0) {
		*why = strerror(errno);
		close(fd);
		return QR_ERR_IO;
	}
	if (!S_ISREG(sb.st_mode)) {
		close(fd);
		*why = "not a regular file";
		return QR_ERR_PARSE;
	}
	uint64_t size = (uint64_t)sb.st_size;
	if (size < min_size) {
		close(fd);
		*why = "file holds " + std::to_string(size) + " bytes, fewer "
		    "than the buffer's byteLength (" +
		    std::to_string(min_size) + ")";
		return QR_ERR_PARSE;
	}
	if (size > max_size) {
		close(fd);
		*why = std::to_string(size) + " bytes";
		return QR_ERR_UNSUPPORTED;
	}

	out->resize((size_t)size);
	size_t got = 0;
	while (got < out->size()) {
		ssize_t r = ::read(fd, out->data() + got, out->size() - got);
		if (r < 0 && errno == EINTR)
			continue;
		if (r < 0) {
			*why = strerror(errno);
			close(fd);
			return QR_ERR_IO;
		}
		if (r == 0)
			break;
		got += (size_t)r;
	}
	close(fd);
	if (got != out->size()) {
		*why = "file shrank while being read";
		return QR_ERR_IO;
	}
	return QR_OK;
}

} // namespace qrg
