#!/bin/sh
# Issue 15's bar for the agent's runtime and I/O: no C++ source file over MAX_FILE lines and no
# function over MAX_FUNCTION lines, each named when it fails.
#   check_code_size.sh MAX_FILE MAX_FUNCTION DIR...
#   check_code_size.sh --self-test     (the checker catches a 501-line file and an 81-line function)
#
# A function's length is counted from the first line of its signature to its closing brace,
# inclusive. Functions are found by matching braces outside comments, strings and character
# literals. A '{' outside any function body opens one when the text before it (since the last ';',
# '{' or '}' outside parentheses) is a signature: it has a '(', only qualifiers or a trailing
# return type after its last ')', no '=' outside brackets, and is not a namespace, class, struct,
# union or enum. Braces inside parentheses (lambdas passed to a call, in a constructor's
# initializer list too) and brace initializers of an initializer list belong to the signature;
# lambdas and local classes count towards the function around them. This reads clang-formatted
# code as the repository keeps it; it is not a C++ parser (a macro that opens a brace, or a lambda
# assigned at namespace scope, is not measured).
set -u

check() {
  max_file=$1 max_function=$2
  shift 2
  files=$(find "$@" -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.hpp' -o -name '*.cc' \) |
          sort)
  [ -n "$files" ] || { echo "check_code_size: no C++ files under $*"; return 1; }
  # shellcheck disable=SC2086
  awk -v max_file="$max_file" -v max_function="$max_function" '
    # Whether the text before a "{" is a function signature: a "(", nothing after the last ")"
    # but qualifiers or a trailing return type, no "=" outside brackets (an initializer), and not
    # a namespace, class, struct, union or enum.
    function is_function(head,    h, i, c, depth, angle, n, rest) {
      h = head
      gsub(/operator[^(]*\(/, "operator(", h)   # operator==, operator<, operator() ...
      if (h !~ /\(/) return 0
      sub(/^[ \t]*template[ \t]*<[^()]*>/, "", h)
      if (h ~ /^[ \t]*((public|protected|private):[ \t]*)?(namespace|class|struct|union|enum)[ \t]/)
        return 0
      rest = h
      sub(/.*\)/, "", rest)
      if (rest !~ /^[ \t]*((const|noexcept|override|final|mutable|volatile|try|&|&&)[ \t]*)*(->.*)?$/)
        return 0
      depth = 0; angle = 0; n = length(h)
      for (i = 1; i <= n; i++) {
        c = substr(h, i, 1)
        if (c == "(" || c == "{" || c == "[") depth++
        else if (c == ")" || c == "}" || c == "]") depth--
        else if (c == "<" && depth == 0) angle++
        else if (c == ">" && depth == 0 && angle > 0) angle--
        else if (c == "=" && depth == 0 && angle == 0) return 0
      }
      return 1
    }
    function finish_file() {
      if (file == "") return
      if (lines > max_file) {
        printf "%s: %d lines, more than %d\n", file, lines, max_file
        failed = 1
      }
    }
    function add_to_head(c) {
      if (c !~ /[ \t]/ && head_line == 0) head_line = FNR
      if (head_line) head = head c
    }
    FNR == 1 {
      finish_file()
      file = FILENAME; lines = 0; depth = 0; in_comment = 0; head = ""; head_line = 0
      func_depth = 0; parens = 0; init_braces = 0
    }
    {
      lines++
      line = $0
      if (!in_comment && line ~ /^[ \t]*#/) next   # preprocessor
      n = length(line)
      prev = ""
      for (i = 1; i <= n; i++) {
        c = substr(line, i, 1)
        if (in_comment) {
          if (c == "*" && substr(line, i + 1, 1) == "/") { in_comment = 0; i++ }
          continue
        }
        if (c == "/" && substr(line, i + 1, 1) == "/") break
        if (c == "/" && substr(line, i + 1, 1) == "*") { in_comment = 1; i++; continue }
        if (c == "\"" || (c == "\047" && !(prev ~ /[0-9A-Fa-f]/ && substr(line, i + 1, 1) ~ /[0-9A-Fa-f]/))) {
          # a string or character literal (a quote between two digits is a digit separator)
          q = c
          for (i++; i <= n; i++) {
            d = substr(line, i, 1)
            if (d == "\\") { i++; continue }
            if (d == q) break
          }
          add_to_head("\"\"")
          prev = q
          continue
        }
        prev = c
        # Inside parentheses (a call, a lambda passed to one) or a brace initializer of a
        # constructor'"'"'s initializer list, braces and semicolons belong to the expression.
        if (c == "(") { parens++; add_to_head(c); continue }
        if (c == ")") { parens--; add_to_head(c); continue }
        if (parens > 0) { add_to_head(c); continue }
        if (init_braces > 0) {
          if (c == "{") init_braces++
          else if (c == "}") init_braces--
          add_to_head(c)
          continue
        }
        if (c == "{") {
          if (func_depth == 0 && is_function(head)) {
            depth++
            func_depth = depth; func_start = head_line; func_name = head
          } else if (func_depth == 0 && head ~ /\)[ \t]*:[^:]/) {
            init_braces = 1   # X::X() : a_{...}: still the signature
            add_to_head(c)
            continue
          } else {
            depth++
          }
          head = ""; head_line = 0
        } else if (c == "}") {
          if (func_depth == depth) {
            len = FNR - func_start + 1
            if (len > max_function) {
              name = func_name
              sub(/[ \t]*\(.*/, "", name); sub(/.*[ \t*&]/, "", name)
              printf "%s:%d: function %s is %d lines, more than %d\n", file, func_start, name, \
                     len, max_function
              failed = 1
            }
            func_depth = 0
          }
          depth--
          head = ""; head_line = 0
        } else if (c == ";") {
          head = ""; head_line = 0
        } else {
          add_to_head(c)
        }
      }
      if (head_line) head = head " "
    }
    END {
      finish_file()
      exit failed
    }
  ' $files
}

if [ "${1:-}" = "--self-test" ]; then
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  fail() { echo "FAIL (self-test): $*"; exit 1; }
  # 500 lines and an 80-line function pass.
  {
    echo 'namespace x {'
    echo 'int f(int a) {'
    i=0; while [ $i -lt 78 ]; do echo "  a += 1'000;  // {"; i=$((i + 1)); done
    echo '}'
    i=0; while [ $i -lt 418 ]; do echo '// "}"'; i=$((i + 1)); done
    echo '}  // namespace x'
  } > "$dir/ok.cpp"
  [ "$(wc -l < "$dir/ok.cpp")" -eq 500 ] || fail "ok.cpp is not 500 lines"
  check 500 80 "$dir" || fail "a 500-line file with an 80-line function was refused"
  # One more line in the file: refused, naming the file.
  echo '// one line too many' >> "$dir/ok.cpp"
  out=$(check 500 80 "$dir") && fail "a 501-line file passed"
  echo "$out" | grep -q "ok.cpp: 501 lines" || fail "the 501-line file is not named: $out"
  rm "$dir/ok.cpp"
  # One more line in a member function: refused, naming the file, the line and the function.
  {
    echo 'struct S {'
    echo '  bool operator==(const S&) const;'
    echo '};'
    echo 'template <class T = int>'
    echo 'std::string S::long_one(const T& t,'
    echo '                        int b) const {'
    i=0; while [ $i -lt 78 ]; do echo '  if (b) { b = 0; }'; i=$((i + 1)); done
    echo '}'
  } > "$dir/long.cpp"
  out=$(check 500 80 "$dir") && fail "an 82-line function passed"
  echo "$out" | grep -q "long.cpp:4: function S::long_one is 82 lines" ||
    fail "the long function is not named: $out"
  rm "$dir/long.cpp"
  # A constructor whose initializer list holds lambdas and a brace initializer is one function.
  {
    echo 'Agent::Agent(int a)'
    echo '    : a_{a},'
    echo '      loops_([this](int m) { publish(m); }, [this] {'
    echo '        log();'
    echo '      }) {'
    i=0; while [ $i -lt 75 ]; do echo '  start();'; i=$((i + 1)); done
    echo '}'
  } > "$dir/ctor.cpp"
  out=$(check 500 80 "$dir") && fail "an 81-line constructor passed"
  echo "$out" | grep -q "ctor.cpp:1: function Agent::Agent is 81 lines" ||
    fail "the long constructor is not named: $out"
  echo "self-test passed"
  exit 0
fi

[ $# -ge 3 ] || { echo "usage: check_code_size.sh MAX_FILE MAX_FUNCTION DIR..."; exit 2; }
max_file=$1 max_function=$2
shift 2
check "$max_file" "$max_function" "$@" || exit 1
echo "every file within $max_file lines and every function within $max_function lines under: $*"
