#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Reruns the examples quoted in README.md and compares their output with the quotes (issue 16:
# "every quoted output must come from the command quoted beside it").
#
# What is an example: a fenced block without a language tag that either starts with `$ CMD`
# lines (each followed by its output; a line ending in `\` continues the command), or whose
# preceding prose (since the previous fenced block) quotes a command in backticks starting with
# `./build/quadcert` (the last such command is the block's). Other blocks (usage synopses, the
# layout, `sh` blocks) are not examples. `quadcert` / `./build/quadcert` in a command is the
# program under test; each block runs in a fresh scratch folder (relative `--out` folders land
# there; files of the repository the command names, such as a --config, are linked in).
#
# How a quote is compared: each quoted line must appear in the command's output (stdout and
# stderr, line-buffered, in their order), in the quoted order; other lines may come between
# (a quote may be an excerpt). A line `...` stands for omitted lines and `...` inside a line for
# any text. Both sides are normalised first, so that only what is meant to be deterministic is
# compared (verdicts, counts, fractions, bounds, values): wall times (`wall time: ...` lines,
# `in 0.12 s`, `(0.085 s;`, `, 0.266 s)`), rates (`boxes/s`), the thread count (`on 2
# threads`) and the number of boxes a checkpoint holds when a timed-out run stops (`holds N
# decided boxes`, `N boxes already decided`) are masked.
#
# Usage: scripts/check-readme-examples.sh [--quick] [--quadcert PATH] [--readme FILE]
#                                         [--only LINE|TEXT] [--list] [--keep] [--self-test]
#   --quick      skip the long examples (about 2 minutes and more, inner-loop-invariant's
#                maps of half a minute and more, or needing mpirun or a
#                timed signal; listed by $LONG below); ctest runs this subset (label readme)
#   --only X     only the blocks starting at README line X, or whose command contains X
#   --list       print the examples found and whether --quick runs them, run nothing
#   --keep       keep the scratch folders (printed)
#   --self-test  check the checker: alter one compared digit of the first quick example in a
#                copy of the README and require that the check of that copy fails
# Exit status: 0 every compared quote matches; 1 a quote is stale (each is printed with the
# output line nearest to it); 2 bad usage or no quadcert.
exec perl -x "$0" "$@"
#!perl
use strict;
use warnings;
use Cwd qw(abs_path getcwd);
use File::Basename qw(dirname);
use File::Path qw(make_path);
use File::Temp qw(tempdir);
use Getopt::Long qw(GetOptions);

my $root = abs_path(dirname(abs_path($0)) . '/..');
my ($quick, $list, $keep, $self_test) = (0, 0, 0, 0);
my $qc = "$root/build/quadcert";
my $readme = "$root/README.md";
my $only;
GetOptions('quick' => \$quick, 'list' => \$list, 'keep' => \$keep, 'self-test' => \$self_test,
           'quadcert=s' => \$qc, 'readme=s' => \$readme, 'only=s' => \$only)
  or exit 2;
# Examples that --quick skips: long runs (v1-ultimate-bound with its MPFI recheck: about
# 2 minutes; lyapunov-check: 10-20 s each with its plots), and those needing mpirun or a
# signal at a given time (the resume example).
my $LONG = qr/v1-ultimate-bound|inner-loop-invariant|\btimeout |mpirun|lyapunov-check/;
# Inputs a quote names but the README does not show; the files here reproduce its message.
my %fixtures = ('bad.toml' => "# a scenario with a misspelt key\n[vehicle]\ninertia_q = 0.002\n");

# ---- the examples of the README ------------------------------------------------------------
sub read_lines {
  my ($file) = @_;
  open(my $fh, '<:encoding(UTF-8)', $file) or die "check-readme-examples: cannot read $file\n";
  my @l = <$fh>;
  chomp @l;
  return @l;
}

# Returns a list of blocks: { line => first line of the block (1-based), long => 0/1,
# commands => [ { cmd => text, expected => [ [README line, text], ... ] } ] }.
sub examples {
  my @lines = @_;
  my (@blocks, @prose);
  my $i = 0;
  while ($i < @lines) {
    my $l = $lines[$i];
    if ($l =~ /^```(\S*)\s*$/) {
      my $lang = $1;
      my $start = $i + 2;  # 1-based number of the first line inside the fence
      my @body;
      $i++;
      while ($i < @lines && $lines[$i] !~ /^```\s*$/) { push @body, [$i + 1, $lines[$i]]; $i++; }
      $i++;
      my $prose = join("\n", @prose);
      @prose = ();
      next if $lang ne '';
      my @commands;
      if (@body && $body[0][1] =~ /^\$ /) {
        my $k = 0;
        while ($k < @body) {
          my $t = $body[$k][1];
          if ($t =~ s/^\$ //) {
            my $cmd = $t;
            while ($cmd =~ s/\s*\\$// && $k + 1 < @body) { $k++; (my $c = $body[$k][1]) =~ s/^\s+//; $cmd .= " $c"; }
            push @commands, { cmd => $cmd, expected => [] };
          } elsif (@commands) {
            push @{ $commands[-1]{expected} }, $body[$k];
          }
          $k++;
        }
      } else {
        my @cmds = ($prose =~ /`(\.\/build\/quadcert[^`]*)`/g);
        next unless @cmds;
        (my $cmd = $cmds[-1]) =~ s/\s*\n\s*/ /g;
        push @commands, { cmd => $cmd, expected => \@body };
      }
      my $long = grep { $_->{cmd} =~ $LONG } @commands;
      push @blocks, { line => $start, long => $long ? 1 : 0, commands => \@commands };
      next;
    }
    push @prose, $l;
    $i++;
  }
  return @blocks;
}

# ---- comparison ------------------------------------------------------------------------------
my $NUM = qr/[0-9]+(?:\.[0-9]+)?(?:e[-+]?[0-9]+)?/;

sub normalise {
  my ($s) = @_;
  $s =~ s/\s+$//;
  return 'wall time: <masked>' if $s =~ /^wall time:/;
  $s =~ s/(\(|, |\bin )$NUM s\b/$1<t> s/g;
  $s =~ s/$NUM boxes\/s/<r> boxes\/s/g;
  $s =~ s/\bon [0-9]+ threads\b/on <n> threads/g;
  $s =~ s/\bholds [0-9]+ decided boxes/holds <n> decided boxes/g;
  $s =~ s/: [0-9]+ boxes already decided/: <n> boxes already decided/g;
  return $s;
}

sub is_elision { return $_[0] =~ /^\s*(\.\.\.|…)\s*$/; }

sub pattern {
  my ($expected) = @_;
  my $p = join('.*', map { quotemeta } split(/\.\.\./, normalise($expected), -1));
  return qr/^$p$/;
}

# The output line most like `want` (the longest common prefix), for the report.
sub nearest {
  my ($want, @got) = @_;
  my ($best, $len) = ('(no output)', -1);
  for my $g (@got) {
    my $n = 0;
    $n++ while $n < length($want) && $n < length($g) && substr($want, $n, 1) eq substr($g, $n, 1);
    ($best, $len) = ($g, $n) if $n > $len;
  }
  return $best;
}

# Compares one command's output with its quote; returns the list of stale quoted lines.
sub compare {
  my ($expected, @got) = @_;
  my @norm = map { normalise($_) } @got;
  my @stale;
  my $at = 0;
  for my $e (@$expected) {
    my ($line, $text) = @$e;
    next if is_elision($text) || $text =~ /^\s*$/;
    my $p = pattern($text);
    my $k = $at;
    $k++ while $k < @norm && $norm[$k] !~ $p;
    if ($k < @norm) {
      $at = $k + 1;
    } else {
      push @stale, [$line, $text, nearest(normalise($text), @norm)];
    }
  }
  return @stale;
}

# ---- running ---------------------------------------------------------------------------------
sub shell_words { my ($c) = @_; return grep { length } split(/\s+/, $c); }

sub run_block {
  my ($block) = @_;
  my $dir = tempdir('qc-readme-XXXXXX', TMPDIR => 1, CLEANUP => !$keep);
  my @report;
  my $n_cmd = 0;
  for my $c (@{ $block->{commands} }) {
    my $cmd = $c->{cmd};
    $n_cmd++;
    for my $w (shell_words($cmd)) {
      $w =~ s/^['"]|['"]$//g;
      if (exists $fixtures{$w} && !-e "$dir/$w") {
        open(my $fh, '>', "$dir/$w") or die;
        print $fh $fixtures{$w};
        close $fh;
      } elsif ($w =~ m{^[A-Za-z0-9_.-]+/[^\s]*$} && $w !~ /^out\// && -f "$root/$w" && !-e "$dir/$w") {
        make_path(dirname("$dir/$w"));
        symlink("$root/$w", "$dir/$w") or die "cannot link $w\n";
      }
    }
    my $run = $cmd;
    $run =~ s{(^|\s)(?:\./build/)?quadcert(?=\s|$)}{$1stdbuf -oL -eL '$qc'}g;
    my $env = '';
    if ($cmd =~ /mpirun/ && $< == 0) {
      $env = 'OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ';
      $env .= 'OMPI_MCA_plm=isolated ' unless system('command -v ssh >/dev/null 2>&1 || command -v rsh >/dev/null 2>&1') == 0;
    }
    my $cwd = getcwd();
    chdir($dir) or die;
    my $t0 = time;
    system('bash', '-c', ($env ne '' ? "export $env; " : '') . "$run > .output-$n_cmd.txt 2>&1 < /dev/null");
    my $status = $? == -1 ? 127 : ($? & 127 ? 128 + ($? & 127) : $? >> 8);
    my $secs = time - $t0;
    my @got = read_lines("$dir/.output-$n_cmd.txt");
    chdir($cwd);
    my @stale = compare($c->{expected}, @got);
    push @report, { cmd => $cmd, status => $status, secs => $secs, stale => \@stale,
                    lines => scalar(grep { !is_elision($_->[1]) } @{ $c->{expected} }) };
  }
  print "  (scratch folder kept: $dir)\n" if $keep;
  return @report;
}

sub check {
  my ($file, $filter) = @_;
  my @blocks = examples(read_lines($file));
  my ($n, $failed, $skipped) = (0, 0, 0);
  for my $b (@blocks) {
    next if defined $filter && $b->{line} ne $filter && !grep { index($_->{cmd}, $filter) >= 0 } @{ $b->{commands} };
    my $what = join(' && ', map { $_->{cmd} } @{ $b->{commands} });
    if ($list) {
      printf "%s:%d %s %s\n", $file, $b->{line}, ($b->{long} ? 'long ' : 'quick'), $what;
      next;
    }
    if ($quick && $b->{long}) {
      $skipped++;
      printf "skip  %s:%d (long; run without --quick) %s\n", $file, $b->{line}, $what;
      next;
    }
    if ($what =~ /mpirun/ && system('command -v mpirun >/dev/null 2>&1') != 0) {
      $skipped++;
      printf "skip  %s:%d (no mpirun) %s\n", $file, $b->{line}, $what;
      next;
    }
    for my $r (run_block($b)) {
      $n++;
      if (@{ $r->{stale} }) {
        $failed++;
        printf "STALE %s:%d %s (exit status %d, %d s)\n", $file, $b->{line}, $r->{cmd}, $r->{status}, $r->{secs};
        for my $s (@{ $r->{stale} }) {
          printf "  README line %d: %s\n  nearest output: %s\n", $s->[0], $s->[1], $s->[2];
        }
      } else {
        printf "ok    %s:%d %s (%d quoted lines, exit status %d, %d s)\n", $file, $b->{line}, $r->{cmd},
               $r->{lines}, $r->{status}, $r->{secs};
      }
    }
  }
  return ($n, $failed, $skipped);
}

if (!$list && !-x $qc) {
  print STDERR "check-readme-examples: no quadcert at $qc (build it, or pass --quadcert PATH)\n";
  exit 2;
}

if ($self_test) {
  # Alter, in a copy, the first digit of the first quick example that the comparison sees.
  my @lines = read_lines($readme);
  my ($block) = grep { !$_->{long} } examples(@lines);
  die "check-readme-examples: no quick example to alter\n" unless $block;
  my ($line, $from, $to);
  OUTER: for my $c (@{ $block->{commands} }) {
    for my $e (@{ $c->{expected} }) {
      my $text = $e->[1];
      next if is_elision($text);
      while ($text =~ /([0-9])/g) {
        my $pos = pos($text) - 1;
        my $alt = $text;
        substr($alt, $pos, 1) = ($1 + 1) % 10;
        if (normalise($alt) ne normalise($text)) { ($line, $from, $to) = ($e->[0], $text, $alt); last OUTER; }
      }
    }
  }
  die "check-readme-examples: nothing to alter in README line $block->{line}\n" unless defined $line;
  $lines[$line - 1] = $to;
  my $dir = tempdir('qc-readme-self-XXXXXX', TMPDIR => 1, CLEANUP => 1);
  open(my $fh, '>:encoding(UTF-8)', "$dir/README.md") or die;
  print $fh map { "$_\n" } @lines;
  close $fh;
  print "self-test: README line $line altered from\n  $from\nto\n  $to\n";
  my ($n, $failed) = check("$dir/README.md", $block->{line});
  if ($failed > 0) {
    print "self-test: the altered quote of README line $line was detected\n";
    exit 0;
  }
  print "self-test: FAILED: the altered quote of README line $line was not detected\n";
  exit 1;
}

my ($n, $failed, $skipped) = check($readme, $only);
exit 0 if $list;
printf "%d of %d commands match their quotes%s\n", $n - $failed, $n,
       $skipped ? " ($skipped blocks skipped)" : '';
exit($failed ? 1 : 0);
