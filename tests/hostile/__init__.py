"""The hostile-input corpus: damaged and hostile workbooks, study files, command lines, case stores
and plugins, each run as a real ``ttt`` process (see corpus.py)."""
