"""Validation of furrow scenes, built on USD's UsdValidation framework.

Importing this package registers every rule in rules.RULES as a
UsdValidation validator named "furrow:<Rule>" (keyword "furrow"), so USD's
own ValidationContext finds them too. validate_file / validate_stage run
them and return report.Issue records; cli_validate is the command line.
"""
from .registry import register_validators
from .report import Issue, format_json, format_text
from .rules import RULES, RULES_BY_ID, Rule
from .runner import UNREADABLE, validate_file, validate_stage

register_validators()

__all__ = ["Issue", "RULES", "RULES_BY_ID", "Rule", "UNREADABLE",
           "format_json", "format_text", "register_validators",
           "validate_file", "validate_stage"]
