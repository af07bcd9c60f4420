#!/usr/bin/env bash
# check_docs.sh DOCS_HTML_DIR — open the built Doxygen pages in headless Chromium and check that every formula
# rendered.
#
# Pages checked: index.html and every page of pages.html ("Related Pages": the tutorials, the results page), plus
# any tutorial_*.html or md_*.html in the folder. For each page, Chromium loads it from file:// (no network needed:
# MathJax is the local copy in html/mathjax), runs its scripts and dumps the DOM. The check fails, naming the page
# and the text, when
#   - the visible text (scripts, styles and code removed) still holds raw TeX delimiters: \( \[ $$ or Doxygen's \f$ \f[,
#     or a raw <tt> (backticks in a heading);
#   - MathJax reports an error (a formula it could not typeset, a file it could not load);
#   - the page has formulas but MathJax typeset fewer of them than the page holds.
# Then every distinct formula of the whole docs (API pages included) is typeset on one generated page, and any
# formula MathJax cannot typeset fails the check, naming the page that holds it.
# Every Chromium run has a time limit (CHECK_DOCS_TIMEOUT seconds, default 60), so the check never hangs.
# Environment: CHROMIUM (default: chromium, else chromium-headless-shell), CHECK_DOCS_TIMEOUT.
set -u

die() { echo "check_docs: $*" >&2; exit 2; }

[ $# -eq 1 ] || die "usage: $0 DOCS_HTML_DIR (e.g. build/release/docs/html)"
html=$(cd "$1" 2>/dev/null && pwd) || die "no such folder: $1"
[ -f "$html/index.html" ] || die "$html/index.html missing: build the docs first (make docs)"
[ -f "$html/mathjax/MathJax.js" ] || die "$html/mathjax/MathJax.js missing: the docs target copies MathJax there"

browser=${CHROMIUM:-}
if [ -z "$browser" ]; then
  for b in chromium chromium-headless-shell; do command -v "$b" >/dev/null && { browser=$b; break; }; done
fi
[ -n "$browser" ] && command -v "$browser" >/dev/null || die "no Chromium found (Debian package: chromium)"
limit=${CHECK_DOCS_TIMEOUT:-60}

tmp=$(mktemp -d /tmp/check_docs.XXXXXX) || die "cannot create a temporary folder"
trap 'rm -rf "$tmp"' EXIT

# The pages: index, the related pages, and any tutorial page whatever its name.
pages=$( {
  echo index.html
  [ -f "$html/pages.html" ] && grep -o 'href="[^"#/:]*\.html' "$html/pages.html" | sed 's/^href="//'
  (cd "$html" && ls tutorial_*.html md_*.html 2>/dev/null)
} | sort -u)
ls "$html"/tutorial_*.html >/dev/null 2>&1 ||
  die "no tutorial_*.html page in $html (a tutorial page needs a {#tutorial_NN} label)"

failures=0 checked=0 formulas_total=0
strip_code='s/<script\b.*?<\/script>//gis; s/<code\b.*?<\/code>//gis; s/<pre\b.*?<\/pre>//gis'

fail() { echo "FAIL $1: $2" >&2; failures=$((failures + 1)); }

for page in $pages; do
  [ -f "$html/$page" ] || { fail "$page" "listed in pages.html but missing"; continue; }
  dom="$tmp/${page%.html}.dom"
  # --virtual-time-budget lets the page's timers (MathJax's queue) run to completion before the DOM is dumped.
  timeout -k 5 "$limit" "$browser" --headless --disable-gpu --no-sandbox --no-first-run --disable-extensions \
    --disable-dev-shm-usage --user-data-dir="$tmp/profile" --virtual-time-budget=15000 \
    --dump-dom "file://$html/$page" >"$dom" 2>"$tmp/chromium.err"
  rc=$?
  if [ $rc -ne 0 ] || [ ! -s "$dom" ]; then
    [ $rc -eq 124 ] && fail "$page" "Chromium did not finish within ${limit} s" ||
      fail "$page" "Chromium failed (exit $rc): $(grep -v -i 'dbus\|bus.cc' "$tmp/chromium.err" | tail -2)"
    continue
  fi
  checked=$((checked + 1))

  # Formulas the page holds (Doxygen writes \f$..\f$ as \(..\) and \f[..\f] as \[..\]) and those MathJax typeset:
  # its HTML-CSS output is one element with id="MathJax-Element-N-Frame" per formula. (tex2jax alone, without the
  # TeX input or the output loaded, would only move each formula into a <script type="math/tex"> and a preview.)
  # Like MathJax's tex2jax, code (<code>, <pre>) is not looked at: a page may show the delimiters as code.
  held=$(perl -0777 -pe "$strip_code" "$html/$page" | grep -o -F -e '\(' -e '\[' | wc -l)
  typeset=$(grep -o 'id="MathJax-Element-[0-9]*-Frame"' "$dom" | wc -l)
  preview=$(grep -o '<span class="MathJax_Preview"[^>]*>[^<][^<]*' "$dom" | head -1 | sed 's/.*>//' | cut -c1-100)
  [ -z "$preview" ] || fail "$page" "MathJax left a formula as its TeX preview (not typeset): $preview"
  formulas_total=$((formulas_total + held))

  # The visible text: scripts, styles and tags removed, the common entities decoded.
  perl -0777 -pe "$strip_code"'; s/<style\b.*?<\/style>//gis; s/<[^>]*>//g;
                  s/&lt;/</g; s/&gt;/>/g; s/&quot;/"/g; s/&#39;/\x27/g; s/&nbsp;/ /g; s/&amp;/&/g' \
    "$dom" >"$tmp/text"
  bad=$(grep -n -F -e '\(' -e '\[' -e '$$' -e '\f$' -e '\f[' -e '<tt>' "$tmp/text" | head -3 | cut -c1-160)
  [ -z "$bad" ] || fail "$page" "raw TeX or markup in the rendered text: $bad"
  err=$(grep -o -e 'class="[^"]*\bmerror\b[^"]*"' -e 'class="MathJax_Error"' "$dom" | head -1)
  [ -z "$err" ] || fail "$page" "MathJax error element: $err"
  loadfail=$(grep -o -e 'File failed to load[^<]*' -e 'Math Processing Error[^<]*' "$tmp/text" | head -1)
  [ -z "$loadfail" ] || fail "$page" "MathJax: $loadfail"
  if [ "$held" -gt 0 ] && [ "$typeset" -lt "$held" ]; then
    fail "$page" "MathJax typeset $typeset of the $held formulas of the page (did MathJax load and run?)"
  fi
  echo "ok   $page: $held formulas, $typeset typeset"
done

# Every formula of the docs (the API pages too) on one page, so that one Chromium run finds any formula MathJax cannot
# typeset (an unknown macro, unbalanced braces). Each formula is a <div> that names the first page holding it.
perl -0777 -e '
  my ($html, $out) = @ARGV;
  opendir(my $d, $html) or die; my @files = sort grep { /\.html$/ } readdir($d);
  open(my $h, "<", "$html/index.html") or die; local $/; my $index = <$h>;
  my ($config) = $index =~ m{(<script type="text/x-mathjax-config">.*?</script>\s*<script[^>]*MathJax\.js"></script>)}s
    or die "no MathJax configuration in index.html\n";
  $config =~ s{src="mathjax/}{src="file://$html/mathjax/};
  my (%seen, $body, $n);
  for my $f (@files) {
    open(my $fh, "<", "$html/$f") or next; my $t = <$fh>;
    $t =~ s/<script\b.*?<\/script>//gis; $t =~ s/<code\b.*?<\/code>//gis; $t =~ s/<pre\b.*?<\/pre>//gis;
    while ($t =~ /(\\\((.*?)\\\)|\\\[(.*?)\\\])/gs) {
      next if $seen{$1}++;
      $n++; $body .= "<div class=\"f\" id=\"f$n\" title=\"$f\">$1</div>\n";
    }
  }
  open(my $o, ">", $out) or die;
  print $o "<!DOCTYPE html><html><head><meta charset=\"utf-8\">$config</head><body>\n$body</body></html>\n";
  print STDERR ($n // 0), "\n";
' "$html" "$tmp/all_formulas.html" 2>"$tmp/all_count" || fail "(all formulas)" "cannot collect the formulas"
unique=$(tail -1 "$tmp/all_count")
if [ "${unique:-0}" -gt 0 ] 2>/dev/null; then
  timeout -k 5 "$limit" "$browser" --headless --disable-gpu --no-sandbox --no-first-run --disable-extensions \
    --disable-dev-shm-usage --allow-file-access-from-files --user-data-dir="$tmp/profile" --virtual-time-budget=30000 \
    --dump-dom "file://$tmp/all_formulas.html" >"$tmp/all.dom" 2>"$tmp/chromium.err"
  rc=$?
  if [ $rc -ne 0 ] || [ ! -s "$tmp/all.dom" ]; then
    fail "(all formulas)" "Chromium failed or timed out (exit $rc)"
  else
    typeset=$(grep -o 'id="MathJax-Element-[0-9]*-Frame"' "$tmp/all.dom" | wc -l)
    [ "$typeset" -ge "$unique" ] || fail "(all formulas)" "MathJax typeset $typeset of the $unique distinct formulas"
    # One line per formula that MathJax marked as an error: the page holding it, the error and the source.
    perl -0777 -ne 'for my $b (split /<div class="f" /) {
        next unless $b =~ /class="[^"]*\bmerror\b/;
        my ($page) = $b =~ /title="([^"]*)"/; my ($src) = $b =~ /<script type="math\/tex[^>]*>(.*?)<\/script>/s;
        (my $msg = $b) =~ s/<script\b.*?<\/script>//gs; $msg =~ s/<[^>]*>//g; $msg =~ s/\s+/ /g;
        print "$page: $msg [source: $src]\n" }' "$tmp/all.dom" | head -10 >"$tmp/all_errors"
    while IFS= read -r line; do
      fail "${line%%: *}" "MathJax cannot typeset a formula: ${line#*: }"
    done <"$tmp/all_errors"
    echo "ok   all pages: $unique distinct formulas, $typeset typeset"
  fi
fi

[ "$checked" -gt 0 ] || die "no page checked"
[ "$formulas_total" -gt 0 ] || fail "(all pages)" "no formula found in any page: nothing was checked"
echo "check_docs: $checked pages, $formulas_total formulas, $failures failures"
[ "$failures" -eq 0 ]
